"""The package's import graph: no cycle, counting imports inside functions (the layers themselves are an
import-linter contract in pyproject.toml, which CI runs)."""

import pytest

grimp = pytest.importorskip("grimp")


def _cycles(graph, root=None):
    """The strongly connected components of more than one module (Tarjan), and self-imports; imports of
    ``root`` left out."""
    modules = sorted(m for m in graph.modules if m != root)
    edges = {m: sorted(set(graph.find_modules_directly_imported_by(m)) - {root}) for m in modules}
    index, low, on_stack, stack, found, counter = {}, {}, set(), [], [], [0]

    def visit(v):
        index[v] = low[v] = counter[0]
        counter[0] += 1
        stack.append(v)
        on_stack.add(v)
        for w in edges[v]:
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in on_stack:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            comp = []
            while True:
                w = stack.pop()
                on_stack.discard(w)
                comp.append(w)
                if w == v:
                    break
            if len(comp) > 1 or v in edges[v]:
                found.append(sorted(comp))

    for m in modules:
        if m not in index:
            visit(m)
    return found


def test_the_import_graph_has_no_cycle():
    graph = grimp.build_graph("xyzw", exclude_type_checking_imports=True)
    # the package root imports its public modules by design; everything below it must be acyclic
    assert _cycles(graph, root="xyzw") == []


def test_a_cycle_is_found():
    class Graph:
        modules = frozenset({"a", "b", "c"})

        def find_modules_directly_imported_by(self, m):
            return {"a": {"b"}, "b": {"a"}, "c": set()}[m]

    assert _cycles(Graph()) == [["a", "b"]]


_LAZY_MODULES = ("xyzw.types.camera", "xyzw.types.interpolation", "xyzw.interop.frames")


def test_import_xyzw_leaves_the_camera_splines_and_frame_graphs_for_their_first_use():
    import subprocess
    import sys

    code = (
        "import sys, xyzw as xw\n"
        f"print([m for m in {_LAZY_MODULES!r} if m in sys.modules])\n"
        "names = [n for n in xw.__all__ if getattr(xw, n, None) is None]\n"
        "print(names, [m for m in {_LAZY_MODULES!r} if m not in sys.modules])\n"
        "print(sorted(set(xw.__all__) - set(dir(xw))))\n"
    ).replace("{_LAZY_MODULES!r}", repr(_LAZY_MODULES))
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout.split("\n")
    assert out[0] == "[]"  # none loaded by the import
    assert out[1] == "[] []"  # every public name resolves, and that loads them
    assert out[2] == "[]"  # dir() lists them before they load


def test_a_lazy_name_is_the_class_its_module_defines():
    import xyzw as xw
    from xyzw.interop.frames import FrameGraph
    from xyzw.types.camera import Camera, project
    from xyzw.types.interpolation import Slerp

    assert (xw.Camera, xw.project, xw.Slerp, xw.FrameGraph) == (Camera, project, Slerp, FrameGraph)
    with pytest.raises(AttributeError, match="no attribute 'Kamera'"):
        xw.Kamera  # noqa: B018


@pytest.mark.parametrize("enabled", [True, False])
def test_import_xyzw_leaves_the_garbage_collector_as_it_found_it(enabled):
    import subprocess
    import sys

    code = f"import gc\n{'gc.enable()' if enabled else 'gc.disable()'}\nimport xyzw\nprint(gc.isenabled())\n"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout.strip()
    assert out == str(enabled)


def test_a_failed_import_of_xyzw_turns_the_garbage_collector_back_on():
    import subprocess
    import sys

    code = (
        "import gc, sys\n"
        "sys.modules['xyzw.types.vector'] = None  # a module of the core that cannot be imported\n"
        "try:\n    import xyzw\nexcept ImportError:\n    print('raised', gc.isenabled())\n"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout.strip()
    assert out == "raised True"


def test_import_xyzw_leaves_the_modules_of_rarer_operations_for_their_first_use():
    import subprocess
    import sys

    rarer = ("xyzw.interop.display", "xyzw.arrays.basis", "xyzw.kernels.lie", "xyzw.arrays.rotation_mean", "xyzw.arrays.rotation_matrix")
    code = (
        f"import sys, numpy as np, xyzw as xw\nrarer = {rarer!r}\n"
        "print([m for m in rarer if m in sys.modules])\n"
        "xw.display, xw.basis, xw.Transform.exp(np.zeros(6)), xw.Rotation.identity((2,)).mean(), xw.Rotation.from_matrix(np.eye(3))\n"
        "print([m for m in rarer if m not in sys.modules])\n"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout.split("\n")
    assert out[:2] == ["[]", "[]"]
