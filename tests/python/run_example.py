"""Runs an example script of examples/python headless with a tiny budget and checks that it
wrote its figures: files that exist and are non-empty PNGs with something drawn."""
import pathlib
import shutil
import subprocess
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.image  # noqa: E402

script, out = sys.argv[1], pathlib.Path(sys.argv[2])
shutil.rmtree(out, ignore_errors=True)
subprocess.run([sys.executable, script, str(out), "--budget", "8"], check=True)
for name in ["worst_trajectory.png", "settling_map.png"]:
    path = out / name
    data = path.read_bytes()
    assert data.startswith(b"\x89PNG\r\n\x1a\n"), name + " is not a PNG"
    pixels = matplotlib.image.imread(path)
    assert pixels.shape[0] > 100 and pixels.shape[1] > 100, (name, pixels.shape)
    assert pixels[..., :3].std() > 0.01, name + " is blank"
assert (out / "report" / "report.json").stat().st_size > 0
print("figures written:", sorted(p.name for p in out.iterdir()))
