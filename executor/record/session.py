"""One recorded run: the sinks writing into a :class:`RunDirectory`, and its completion.

:meth:`RecordingSession.sinks` are handed to the executor; :meth:`RecordingSession.finish`
closes them (closing twice is harmless), renames ``run.rrd``/``run.mcap`` to their real names,
writes every task tree revision (FOON text and JSON) and finally ``summary.json``. If the run
dies before ``finish``, only ``.partial`` files are left.
"""

from __future__ import annotations

import contextlib
from pathlib import Path
from typing import Any

from executor.events import EventSink
from executor.record import layout as L
from executor.record.base import FanOut
from executor.record.rundir import RunDirectory, revision_name
from executor.record.summary_sink import SummarySink


class RecordingSession:
    def __init__(
        self,
        directory: str | Path,
        *,
        run_id: str,
        rrd: bool = True,
        mcap: bool = True,
        camera: bool = False,
        wall_clock: bool = False,
    ) -> None:
        self.dir = RunDirectory(directory)
        self.dir.clear()
        self.run_id = run_id
        self.summary_sink = SummarySink(wall_clock=wall_clock)
        self.files: list[str] = []
        sinks: list[EventSink] = []
        if rrd:
            from executor.record.rerun_sink import RerunSink, recording_id_for

            rec_id = recording_id_for(run_id)
            sinks.append(
                RerunSink(
                    self.dir.partial(L.RUN_RRD), recording_id=rec_id, camera=camera, wall_clock=wall_clock
                )
            )
            self.files.append(L.RUN_RRD)
        if mcap:
            from executor.record.mcap_sink import McapSink

            sinks.append(McapSink(self.dir.partial(L.RUN_MCAP), wall_clock=wall_clock))
            self.files.append(L.RUN_MCAP)
        sinks.append(self.summary_sink)
        self.recorders = FanOut(sinks)

    @property
    def sinks(self) -> list[EventSink]:
        return list(self.recorders.sinks)

    def abandon(self) -> None:
        """After a crash: close the sinks (errors ignored) and commit nothing."""
        with contextlib.suppress(Exception):  # the original error is what matters
            self.recorders.close()

    def finish(self, **extra: Any) -> dict[str, Any]:
        """Close the sinks, commit the files, write the task trees and ``summary.json`` (last)."""
        self.recorders.close()
        files = {name: str(self.dir.commit(name)) for name in self.files}
        for t in self.summary_sink.trees:
            self.dir.write_text(revision_name(L.RUN_TREE_FOON, t.revision), t.foon_text)
            self.dir.write_json(revision_name(L.RUN_TREE_JSON, t.revision), t.tree)
            for base in (L.RUN_TREE_FOON, L.RUN_TREE_JSON):
                name = revision_name(base, t.revision)
                files[name] = str(self.dir.final(name))
        files[L.RUN_SUMMARY] = str(self.dir.final(L.RUN_SUMMARY))
        summary = self.summary_sink.summary(directory=str(self.dir.path), files=files, **extra)
        self.dir.write_json(L.RUN_SUMMARY, summary)
        return summary
