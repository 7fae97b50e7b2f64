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
