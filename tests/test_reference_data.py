"""The reference data the tests compare against must be in the repository: a missing folder would
silently empty the parametrised comparisons, so it fails here instead."""

from pathlib import Path

REFERENCE = Path(__file__).resolve().parent / "data" / "reference"


def test_reference_data_present():
    assert REFERENCE.is_dir(), f"reference data not found at {REFERENCE}"
    assert len(list((REFERENCE / "bicycleparameters").glob("*Benchmark.txt"))) >= 10
    assert (REFERENCE / "bicycleparameters" / "LICENSE.txt").is_file()
    assert (REFERENCE / "tyres" / "mf-mc-evangelou-2004.toml").is_file()
    assert (REFERENCE / "motorcycles" / "sharp-limebeer-2001-tourer.toml").is_file()


def test_library_ships_its_licence_and_sources():
    package = Path(__file__).resolve().parents[1] / "src" / "singletrack" / "vehicles"
    assert (package / "library" / "bicycleparameters" / "LICENSE.txt").is_file()
    for name in ("sharp-limebeer-2001-tourer.toml", "bikesim-style-sport-touring-cruiser.toml"):
        assert (package / "sources" / name).read_bytes() == (REFERENCE / "motorcycles" / name).read_bytes()
