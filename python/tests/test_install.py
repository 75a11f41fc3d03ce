"""The install rule: `cmake --install build --component python --prefix P`
puts the module in P/lib/python3/dist-packages, where a fresh interpreter
imports it (with that directory on PYTHONPATH, as docs/python.md §1 says) and finds
the same version and kernels."""
import os
import subprocess
import sys

from conftest import env_path


def test_installed_module_imports(tmp_path):
    prefix = tmp_path / "prefix"
    subprocess.run([os.environ["CMAKE_COMMAND"], "--install", str(env_path("GLINT_BUILD_DIR")), "--component", "python",
                    "--prefix", str(prefix)], check=True, capture_output=True)
    site = prefix / "lib/python3/dist-packages"
    installed = list(site.glob("glint.*.so"))
    assert len(installed) == 1, f"installed: {list(prefix.rglob('*'))}"
    code = ("import glint, numpy as np; print(glint.__file__); print(glint.__version__); "
            "print(int(glint.detect('safe', np.array([[[0, 0, 1], [0, 1, 1], [1, 0, 1]]], np.float32), [0, 0, 1])[0]))")
    env = {k: v for k, v in os.environ.items() if k != "PYTHONPATH"}
    result = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, env={**env, "PYTHONPATH": str(site)})
    assert result.returncode == 0, result.stderr
    path, version, detected = result.stdout.split()
    assert path == str(installed[0]) and version == os.environ["GLINT_VERSION"] and detected == "1"
    # Only the module goes to the python component: not the C++ package.
    assert sorted(p.relative_to(prefix).as_posix() for p in prefix.rglob("*") if p.is_file()) == \
        [installed[0].relative_to(prefix).as_posix()]
