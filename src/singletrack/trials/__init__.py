"""Instrumented-bicycle trials (Cain & Perkins (2012) sections 2.1-2.3, 2.5): the trial format, the data
reduction to steady blocks, the model comparison and its statistics, and synthetic trials."""

from singletrack.trials.batch import BatchResult, process_folder, process_trials
from singletrack.trials.compare import fit_tables, lean_table, linear_fit, model_predictions
from singletrack.trials.format import Trial, TrialMeta, find_trials, read_trial, write_trial
from singletrack.trials.reduce import reduce_signals, reduce_trial
from singletrack.trials.synthetic import cain2012_protocol, synthetic_trial

__all__ = [
    "BatchResult",
    "Trial",
    "TrialMeta",
    "cain2012_protocol",
    "find_trials",
    "fit_tables",
    "lean_table",
    "linear_fit",
    "model_predictions",
    "process_folder",
    "process_trials",
    "read_trial",
    "reduce_signals",
    "reduce_trial",
    "synthetic_trial",
    "write_trial",
]  # fmt: skip
