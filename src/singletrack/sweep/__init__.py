"""Design-space sweeps: vectorised kernels over designs x speeds, in-process or on Dask.

>>> from singletrack.sweep import spec_from_dict, run_sweep
>>> spec = spec_from_dict({"vehicle": "benchmark", "analysis": "linear", "speeds": "0:10:5",
...                        "grid": {"c": [0.06, 0.08]}})
>>> ds = run_sweep(spec).dataset
>>> ds["weave_speed_mps"].round(3).values.tolist()
[4.045, 4.292]
"""

from singletrack.sweep.designs import (
    DERIVED_QUANTITIES,
    DesignSpace,
    apply_quantities,
    design_space,
    physical_designs,
)
from singletrack.sweep.run import SweepResult, run_sweep
from singletrack.sweep.spec import SampleSpec, SweepSpec, read_spec, spec_from_dict

__all__ = [
    "DERIVED_QUANTITIES",
    "DesignSpace",
    "SampleSpec",
    "SweepResult",
    "SweepSpec",
    "apply_quantities",
    "design_space",
    "physical_designs",
    "read_spec",
    "run_sweep",
    "spec_from_dict",
]
