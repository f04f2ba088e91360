"""band.yaml needs only numpy and PyYAML: bands and crystal never load phonopy."""

import subprocess
import sys

import granphon.io.band_yaml
import granphon.io.phonopy


def test_band_yaml_is_written_without_loading_phonopy(tmp_path):
    out = tmp_path / "band.yaml"
    code = (
        "import sys\n"
        "import granphon.bands, granphon.crystal, granphon\n"
        "from granphon.io.band_yaml import read_band_yaml, write_band_yaml\n"
        "c = granphon.paper_crystal()\n"
        "bs = c.band_structure('GX', 12)\n"
        f"bs.write_band_yaml({str(out)!r})\n"
        f"write_band_yaml(bs, {str(out)!r}, force=True, crystal=c, eigenvectors=True)\n"
        f"assert read_band_yaml({str(out)!r})['frequency'].shape == (12, 6)\n"
        "loaded = sorted(m for m in sys.modules if m.split('.')[0] == 'phonopy')\n"
        "assert not loaded, loaded\n"
    )
    run = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120)
    assert run.returncode == 0, run.stderr
    assert out.stat().st_size > 1000


def test_phonopy_module_re_exports_the_band_yaml_functions():
    assert granphon.io.phonopy.write_band_yaml is granphon.io.band_yaml.write_band_yaml
    assert granphon.io.phonopy.read_band_yaml is granphon.io.band_yaml.read_band_yaml
    for name in granphon.io.phonopy.__all__:
        assert hasattr(granphon.io.phonopy, name), name
