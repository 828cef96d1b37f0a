"""Running a job, from options to files: read and plan a file (plan.py), build the planned
buildings into a document (document.py, solids.py), in worker processes where there are
several (chunks.py, work.py), tile by tile for big cities (tiled.py, distributed.py), and
write the outputs (outputs.py). pipeline.py holds the two runs that the toolbar, the batch
and scripts call; options travel as one core.options.RunOptions."""
