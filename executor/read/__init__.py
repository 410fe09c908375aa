"""Reading recordings back: the recording model, MCAP reading and verification, .rrd reading."""

from executor.read.events import event_from_dict, events_from_recording, executor_logs
from executor.read.files import PARTIAL, read_recording, recording_format, run_recordings
from executor.read.mcap import read_mcap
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
