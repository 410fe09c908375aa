"""Recorders: sinks of the executor's event stream (Rerun .rrd, MCAP .mcap)."""
