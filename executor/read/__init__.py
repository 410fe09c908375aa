"""Reading recordings back: the recording model, MCAP reading, .rrd reading, and the integrity checks
of both formats side by side (:mod:`executor.read.mcap_checks`, :mod:`executor.read.rrd_checks`)."""

from executor.read.files import PARTIAL, read_recording, recording_format, run_recordings
from executor.read.mcap import read_mcap
from executor.read.recorded_events import event_from_dict, events_from_recording, executor_logs
from executor.read.recording import PoseTrack, RawMessage, RecordedFU, Recording
from executor.read.rrd import read_rrd, rrd_frames

__all__ = [
    "PARTIAL",
    "PoseTrack",
    "RawMessage",
    "RecordedFU",
    "Recording",
    "event_from_dict",
    "events_from_recording",
    "executor_logs",
    "read_mcap",
    "read_recording",
    "read_rrd",
    "recording_format",
    "rrd_frames",
    "run_recordings",
]
