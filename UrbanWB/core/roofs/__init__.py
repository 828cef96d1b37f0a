"""Roof plans (pure): which roof each piece gets, its ridge direction and heights."""
