"""The method's GIS module (Sugihara & Hayashi): footprint cleaning, round-part fitting,
offset contours, turn strings and decomposition. Pure shapely/numpy."""
