"""Running a build: plan a file (build/plan.py), put the planned buildings into a document
(build/document.py), in worker processes where there are several (build/workers.py)."""
