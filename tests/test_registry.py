"""Demo discovery: ids are module names, broken demos are reported, not fatal."""

from __future__ import annotations

import sys
import textwrap

import pytest

from viewer.registry import DemoError, Registry

GOOD = '''
from viewer.demo import Demo
from viewer.params import Float, Schema

class Good(Demo):
    id = "good"
    title = "A good demo"
    section = "9. Tests"
    schema = Schema((Float("x", 0.5, "x", lo=0, hi=1),))

    def render(self, frame):
        pass

DEMO = Good
'''


@pytest.fixture
def pkg(tmp_path, monkeypatch):
    name = f"tmpdemos_{tmp_path.name.replace('-', '_')}"
    root = tmp_path / name
    root.mkdir()
    (root / "__init__.py").write_text("")
    (root / "good.py").write_text(GOOD)
    (root / "wrong_id.py").write_text(GOOD.replace('id = "good"', 'id = "other"'))
    (root / "no_demo.py").write_text("x = 1\n")
    (root / "broken.py").write_text("def oops(:\n")
    (root / "_private.py").write_text("raise RuntimeError('never imported')\n")
    monkeypatch.syspath_prepend(str(tmp_path))
    yield name
    for m in [m for m in sys.modules if m.startswith(name)]:
        del sys.modules[m]


def test_ids_skip_private_modules(pkg):
    assert Registry(pkg).ids() == ["broken", "good", "no_demo", "wrong_id"]


def test_load_and_errors(pkg):
    reg = Registry(pkg)
    assert reg.load("good").title == "A good demo"
    with pytest.raises(DemoError, match=r"unknown demo 'nope' \(did you mean 'no_demo'\?\); valid demos: broken, good"):
        reg.load("nope")
    with pytest.raises(DemoError, match="must equal the module name"):
        reg.load("wrong_id")
    with pytest.raises(DemoError, match="has no DEMO"):
        reg.load("no_demo")
    with pytest.raises(DemoError, match="failed to import: SyntaxError"):
        reg.load("broken")


def test_all_collects_errors_instead_of_raising(pkg):
    reg = Registry(pkg)
    assert [c.id for c in reg.all()] == ["good"]
    assert set(reg.errors) == {"broken", "no_demo", "wrong_id"}
    assert list(reg.by_section()) == ["9. Tests"]


def test_reload_picks_up_an_edit(pkg, tmp_path):
    reg = Registry(pkg)
    old = reg.load("good")
    (tmp_path / pkg / "good.py").write_text(GOOD.replace("A good demo", "Edited"))
    new = reg.reload("good")
    assert new.title == "Edited" and new is not old


def test_real_demos_follow_the_conventions():
    from viewer.lecture import SECTIONS

    reg = Registry()
    for cls in reg.all():
        assert cls.title and cls.notes.strip(), cls.id
        assert cls.section in SECTIONS, f"{cls.id}: section {cls.section!r} is not one of the lecture's {SECTIONS}"
        for p in cls.schema:
            assert p.help.strip(), f"{cls.id}.{p.name} has no explanation"
        for story in cls.stories.values():
            values = cls.schema.defaults()
            for step in story.steps:
                values.update(step.params)  # every story step is valid
                cls.validate(values)
    assert not reg.errors, reg.errors


def test_demo_modules_are_importable_without_side_effects():
    import subprocess

    code = textwrap.dedent("""
        import sys
        from viewer.registry import Registry
        Registry().all()
        heavy = {'pyvista', 'vtk', 'vtkmodules', 'trimesh', 'scipy', 'glfw', 'imgui_bundle', 'PIL'}
        print(sorted({m.split('.')[0] for m in sys.modules} & heavy))
    """)
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout
    assert out.strip() == "[]"
