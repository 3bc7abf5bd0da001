"""The README's Python example, run as a user would paste it: it must keep working."""

import os
import re
import subprocess
import sys

from conftest import SOURCE_DIR


def test_the_readme_example_trims_and_plots(tmp_path):
    readme = (SOURCE_DIR / "README.md").read_text()
    blocks = re.findall(r"```python\n(.*?)```", readme, re.S)
    assert blocks, "README.md has no ```python block"
    code = blocks[0]
    assert len(code.strip().splitlines()) <= 5  # the promise: five lines
    # Run from a scratch folder with the example's path made absolute, so that its outputs
    # (out/maps, M2cn.png) land there and not in the source tree.
    code = code.replace('"examples/', f'"{SOURCE_DIR}/examples/')
    env = dict(os.environ, MPLBACKEND="Agg")
    subprocess.run([sys.executable, "-W", "error::DeprecationWarning", "-c", code], cwd=tmp_path,
                   env=env, check=True)
    assert (tmp_path / "out/maps/main_c_total.csv").is_file()
    assert (tmp_path / "M2cn.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
