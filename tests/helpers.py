"""Small comparison helpers shared by the model tests."""

import numpy as np
import pytest
import sympy


def approx(expected, rtol):
    """pytest.approx with a purely relative tolerance (no hidden abs=1e-12)."""
    return pytest.approx(expected, rel=rtol, abs=0)


def assert_response_matches(actual, expected, rtol=1e-6, atol=1e-9):
    """Two sampled responses agree, atol scaled by the largest expected value."""
    scale = np.max(np.abs(expected))
    np.testing.assert_allclose(actual, expected, rtol=rtol, atol=atol * scale)


def same(expected, actual) -> bool:
    """Two sympy expressions are equal."""
    return sympy.simplify(expected - actual) == 0


def run_node(source: str, payload) -> object:
    """Run JavaScript ``source`` as an ES module in Node.js with ``INPUT`` bound to
    ``payload`` (JSON); the module prints its answer with ``output(value)``, as JSON."""
    import json
    import shutil
    import subprocess
    import tempfile

    node = shutil.which("node")
    if node is None:
        raise FileNotFoundError("node is missing: the JavaScript tests need Node.js")
    with tempfile.NamedTemporaryFile("w", suffix=".json", delete=False) as f:
        json.dump(payload, f)
    prelude = ("import { readFileSync } from 'node:fs';\n"
               f"const INPUT = JSON.parse(readFileSync({json.dumps(f.name)}, 'utf8'));\n"
               "const output = (value) => process.stdout.write(JSON.stringify(value));\n")
    done = subprocess.run([node, "--input-type=module"], input=prelude + source,
                          capture_output=True, text=True, timeout=120)
    if done.returncode:
        raise RuntimeError(f"node failed:\n{done.stderr[-3000:]}")
    return json.loads(done.stdout)
