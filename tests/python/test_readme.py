"""The README's Python example runs as written, from the repository's root, and computes what it says."""
import contextlib
import io
import os
import re

import numpy as np

import fapbayes


def test_readme_example(source):
    text = (source / "README.md").read_text()
    blocks = re.findall(r"```python\n(.*?)```", text, flags=re.S)
    assert len(blocks) == 1, "the README has one Python example"
    namespace = {}
    out = io.StringIO()
    cwd = os.getcwd()
    os.chdir(source)
    try:
        with contextlib.redirect_stdout(out):
            exec(compile(blocks[0], "README.md", "exec"), namespace)
    finally:
        os.chdir(cwd)
    cm, data, p = namespace["cm"], namespace["data"], namespace["p"]
    assert cm.shape == (6, 6) and cm.sum() == len(data) == 48
    # by-subject cross-validation on samples drawn from the model's own Gaussians: far above chance (1/6)
    assert np.trace(cm) / cm.sum() > 0.6
    assert f"accuracy {np.trace(cm) / cm.sum():.3f} on 48 samples" in out.getvalue()
    assert list(p.to_pandas().columns)[:5] == ["id", "true", "predicted", "intensity", "reference"]
