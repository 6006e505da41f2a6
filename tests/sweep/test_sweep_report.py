"""The report section's statement follows from the search it runs."""

from __future__ import annotations

from singletrack.report.build import SECTION_BUILDERS
from singletrack.report.sections.sweep import sweep_section
from singletrack.sweep.search import backward_stability_search


def test_section_states_what_the_search_found():
    s = sweep_section(n=256)
    text = " ".join(i.html for i in s.items if i.kind == "text")
    r = backward_stability_search(n=256)
    if r.found:
        assert f"{len(r.stable)} designs are self-stable backwards" in text
    else:
        assert f"None of the {r.n_designs} sampled designs is self-stable backwards" in text
        assert f"{r.closest[0]['min_max_real_eigenvalue_per_s']:.3f} 1/s" in text
        assert f"{r.benchmark_min_max_real_per_s:.3f} 1/s for the benchmark" in text
    assert any(i.kind == "figure" for i in s.items)
    assert "seed" not in text.lower()
    assert dict(SECTION_BUILDERS)["design-space sweeps"].__name__ == "_sweep"


def test_benchmark_is_unstable_at_every_backward_speed():
    """Independent check of the search's premise: lambda(-v) = -lambda(v) and the benchmark's
    castor eigenvalue is negative at every forward speed (Meijaard et al. 2007, Fig. 3), so
    ridden backwards it always has an eigenvalue with a positive real part."""
    import numpy as np

    from singletrack import eigen_sweep, load_vehicle

    v = np.linspace(0.1, 10.0, 100)
    fwd = eigen_sweep(load_vehicle("benchmark"), v, vectors=False).eigenvalues
    bwd = eigen_sweep(load_vehicle("benchmark"), -v, vectors=False).eigenvalues
    np.testing.assert_allclose(np.sort_complex(bwd), np.sort_complex(-fwd), atol=1e-9)
    assert np.all(bwd.real.max(-1) > 0)
