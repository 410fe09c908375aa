"""Recorders: sinks of the executor's event stream (Rerun .rrd, MCAP .mcap).

Modules (imported on demand; this package imports nothing heavy):

* :mod:`~executor.record.layout` — the contract: MCAP topics, schema names, Rerun entity paths,
  run-directory file names;
* :mod:`~executor.record.base` — the recorder interface (:class:`Recorder` dispatch,
  :class:`FanOut` to several sinks), event bodies without wall clock, pose-change detection;
* :mod:`~executor.record.mcap_sink` — :class:`McapSink` (zstd chunks with CRCs, a chunk per FU);
* :mod:`~executor.record.rerun_sink` — :class:`RerunSink` (headless ``.rrd`` with a blueprint);
* :mod:`~executor.record.event_columns` — events as ``foon.<EventClass>`` Rerun components (the
  Rerun sink writes them, the ``.rrd`` reader reads them);
* :mod:`~executor.record.drawing` — what both sinks draw: open containers, labels and their
  colours, the layered task-tree layout;
* :mod:`~executor.record.summary_sink` — what ``summary.json`` says, from the events;
* :mod:`~executor.record.progress` — the terminal progress bars (records nothing);
* :mod:`~executor.record.schemas` — the JSON Schemas in ``schemas/``;
* :mod:`~executor.record.rundir`, :mod:`~executor.record.session` — a run directory written
  under temporary names and committed when complete;
* :mod:`~executor.read` — reading recordings back (replay, diff, audit).
"""
