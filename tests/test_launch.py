"""The doors into the course (tools/launch.py): every notebook opens with the install
cell, the cell installs ctrlmodels where it is missing (a fresh virtual environment,
from a wheel of this repository instead of the network), does nothing where it is
there, and says what is wrong when pip cannot reach the package; the JupyterHub links
are nbgitpuller's."""

import os
import shutil
import subprocess
import sys
import venv
from pathlib import Path
from urllib.parse import parse_qs, urlsplit

import nbformat
import pytest

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "tools"))
import launch  # noqa: E402

pytestmark = pytest.mark.integration      # builds a wheel and a virtual environment


def test_every_notebook_opens_with_the_install_cell():
    assert launch.notebooks(), "no notebooks found"
    for path in launch.notebooks():
        nb = nbformat.read(path, as_version=4)
        cell = launch.install_cell(nb)
        assert cell is not None, f"{path.name}: its first code cell is not the install cell"
        assert cell.source == launch.install_cell_source(), path.name
        assert cell.outputs == [], path.name
    assert launch.main(["install-cell"]) == 0


def test_the_cell_installs_from_the_repository_and_branch_of_the_settings():
    s = launch.settings()
    assert launch.requirement() == f"ctrlmodels @ git+{s['url']}.git@{s['branch']}"
    assert f'"{launch.requirement()}"' in launch.install_cell_source()
    assert len(launch.install_cell_source().splitlines()) <= 15     # short, and readable


@pytest.fixture(scope="module")
def bare_python(tmp_path_factory):
    """A fresh virtual environment without ctrlmodels that sees this one's other packages
    (a .pth file naming its site-packages, whose editable-install hooks it does not run),
    and a wheel of this repository."""
    folder = tmp_path_factory.mktemp("bare")
    venv.EnvBuilder(with_pip=False).create(folder / "venv")
    python = folder / "venv" / "bin" / "python"
    site = subprocess.run([str(python), "-c", "import site; print(site.getsitepackages()[0])"],
                          capture_output=True, text=True, check=True).stdout.strip()
    ours = [p for p in sys.path if p.endswith("site-packages")][0]
    Path(site, "outer.pth").write_text(ours + "\n")
    source, wheels = folder / "source", folder / "wheels"     # built out of the clone
    source.mkdir()
    for name in ("pyproject.toml", "README.md"):
        shutil.copy(ROOT / name, source / name)
    shutil.copytree(ROOT / "ctrlmodels", source / "ctrlmodels",
                    ignore=shutil.ignore_patterns("__pycache__"))
    subprocess.run([sys.executable, "-m", "pip", "wheel", "--quiet", "--no-deps",
                    "--no-build-isolation", "--wheel-dir", str(wheels), str(source)],
                   check=True, capture_output=True)
    return python, next(wheels.glob("ctrlmodels-*.whl"))


def run_cell(python, source: str, **env):
    environment = {**os.environ, "PIP_NO_INDEX": "1", "PIP_DISABLE_PIP_VERSION_CHECK": "1",
                   **env}
    environment.pop("PYTHONPATH", None)
    return subprocess.run([str(python), "-c", launch.install_cell_source() + "\n" + source],
                          capture_output=True, text=True, env=environment, cwd="/",
                          timeout=300)


def test_the_cell_installs_ctrlmodels_where_it_is_missing(bare_python):
    python, wheel = bare_python
    before = subprocess.run([str(python), "-c", "import ctrlmodels"], capture_output=True,
                            cwd="/")
    assert before.returncode != 0, "the bare environment already has ctrlmodels"
    done = run_cell(python, "import ctrlmodels, ctrlmodels.microsims; print(ctrlmodels.__file__)",
                    CTRLMODELS_SOURCE=str(wheel))
    assert done.returncode == 0, done.stderr
    assert f"Installing ctrlmodels from {wheel}" in done.stdout
    assert str(python.parents[1]) in done.stdout.splitlines()[-1]     # into the bare venv
    again = run_cell(python, "", CTRLMODELS_SOURCE="ctrlmodels-nowhere")
    assert (again.returncode, again.stdout, again.stderr) == (0, "", "")


def test_without_the_network_the_cell_says_so(bare_python, tmp_path):
    python, _ = bare_python
    target = tmp_path / "empty-venv"
    venv.EnvBuilder(with_pip=False).create(target)
    bare = target / "bin" / "python"
    site = subprocess.run([str(bare), "-c", "import site; print(site.getsitepackages()[0])"],
                          capture_output=True, text=True, check=True).stdout.strip()
    Path(site, "outer.pth").write_text(
        [p for p in sys.path if p.endswith("site-packages")][0] + "\n")
    done = run_cell(bare, "")          # the real requirement, and no index to reach
    assert done.returncode != 0
    assert "could not install ctrlmodels from ctrlmodels @ git+" in done.stderr
    assert "needs the internet" in done.stderr


def test_where_ctrlmodels_is_installed_the_cell_does_nothing():
    done = run_cell(sys.executable, "", CTRLMODELS_SOURCE="ctrlmodels-nowhere")
    assert (done.returncode, done.stdout, done.stderr) == (0, "", "")


def test_hub_links_are_nbgitpuller_links_to_each_notebook():
    s = launch.settings()
    link = launch.hub_link("https://hub.example.edu/", "notebooks/04-mass-spring-damper.ipynb")
    parts = urlsplit(link)
    assert (parts.scheme, parts.netloc, parts.path) == ("https", "hub.example.edu",
                                                        "/hub/user-redirect/git-pull")
    query = {k: v[0] for k, v in parse_qs(parts.query).items()}
    folder = s["url"].rsplit("/", 1)[-1]
    assert query == {"repo": s["url"], "branch": s["branch"],
                     "urlpath": f"lab/tree/{folder}/notebooks/04-mass-spring-damper.ipynb"}
    with pytest.raises(ValueError, match="the hub must be an http"):
        launch.hub_link("hub.example.edu", "notebooks/x.ipynb")


def test_hub_links_table_lists_every_notebook(capsys):
    assert launch.main(["hub-links", "https://hub.example.edu"]) == 0
    table = capsys.readouterr().out
    for path in launch.notebooks():
        assert f"notebooks/{path.name}" in table


def test_binder_builds_the_locked_environment_with_the_package():
    """repo2docker (Binder) reads the first configuration folder it finds, binder/ or
    .binder/, else the repository's root; a Dockerfile there would replace everything.
    Here it finds the root's environment.yml (the lock's pins, tests/test_environment.py)
    and installs ctrlmodels from the repository by its pip section: a local requirement,
    which also makes repo2docker copy the repository in before it builds the environment
    (its 'preassembly' from environment.yml alone is skipped)."""
    import yaml

    assert not (ROOT / "binder").exists() and not (ROOT / ".binder").exists()
    for other in ("Dockerfile", "Project.toml", "install.R", "apt.txt", "runtime.txt",
                  "requirements.txt", "setup.py", "Pipfile"):
        assert not (ROOT / other).exists(), f"{other} would change what repo2docker builds"
    environment = yaml.safe_load((ROOT / "environment.yml").read_text())
    assert "python=3.11" in environment["dependencies"]
    pip = next(d["pip"] for d in environment["dependencies"] if isinstance(d, dict))
    assert pip[-1] == "--editable ."
    assert any(line.startswith("anywidget==") for line in pip), "the widget library, pinned"


def test_hub_links_are_the_websites_jupyterhub_button():
    """The JupyterHub button sphinx-book-theme puts on a page once
    ``launch_buttons.jupyterhub_url`` is set: the same link, for the same notebook."""
    from types import SimpleNamespace

    from sphinx_book_theme.header_buttons.launch import add_launch_buttons

    s = launch.settings()
    _, org, repo = s["url"].rsplit("/", 2)
    page = "notebooks/04-mass-spring-damper"
    app = SimpleNamespace(
        env=SimpleNamespace(doc2path=lambda name: f"{name}.ipynb",
                            metadata={page: {"kernelspec": {}}}),
        config={"html_theme_options": {
            "launch_buttons": {"jupyterhub_url": "https://hub.example.edu",
                               "notebook_interface": "jupyterlab"},
            "repository_branch": s["branch"], "path_to_docs": ""}})
    context = {"pagename": page, "header_buttons": [], "sourcename": f"{page}.ipynb",
               "github_url": "https://github.com", "github_user": org, "github_repo": repo}
    add_launch_buttons(app, page, "page.html", context, None)
    links = [b["url"] for group in context["header_buttons"] for b in group.get("buttons", [])
             if b.get("text") == "JupyterHub"]
    assert links == [launch.hub_link("https://hub.example.edu", f"{page}.ipynb")]
