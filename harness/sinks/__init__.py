"""What a flown case becomes: files (parquet, metrics.json), the Rerun
recording, the report and the gate's verdict.  A sink only reads results
(harness.pipeline); nothing below imports a sink."""
