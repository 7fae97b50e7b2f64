"""One command: xyzw against every peer in the same run, and the ratio tables.

    .venv/bin/python bench/startup_memory.py > bench/startup.json
    .venv/bin/python bench/run.py --results bench/results.json --startup bench/startup.json --out docs/performance.md
    .venv/bin/python bench/run.py --render bench/results.json --startup bench/startup.json --out docs/performance.md

Runs ``peers_bench.py`` (the peers' adapters) with ``xyzw_plugin.py`` in both
regimes (the batch regime ``--rounds`` times at each N, merged by the bench's
own ``merge_runs``), then reports per operation: xyzw's time, the fastest peer
(numba reference loops excluded), their ratio, and each one's multiple of the
memory-bandwidth floor (bytes read once + written once over the copy
bandwidth measured in the same runs); for the scalar regime, ns per call and
the ratio to each peer; and ``listed_ops.py``'s single-value operations (the
ahead-of-time issue's list, ``T @ p`` and ``T @ v`` among them) against PyGLM.
"""

from __future__ import annotations

import argparse
import json
import platform
import subprocess
import sys
import tempfile
from pathlib import Path

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))
from peers_bench import merge_runs  # noqa: E402

XYZW = ("xyzw", "xyzw-numpy")
SLOW_PEERS = ("scipy", "pytransform3d", "pyrr")
SCALAR_PEERS = ("scipy", "pyrr", "transforms3d", "pytransform3d", "spatialmath")


def _is_peer(impl: str) -> bool:
    return not impl.startswith("xyzw") and not impl.startswith("numba") and impl != "python-slots"


def peers_of(rs: list[dict]) -> list[dict]:
    return [r for r in rs if _is_peer(r["impl"])]


def verdict(t: float | None, slow: list[dict]) -> str:
    """Whether ``t`` beats every one of the slow peers (scipy, pytransform3d, pyrr) timed on the op."""
    return "yes" if t is not None and all(t < r["median_s"] for r in slow) else ("–" if not slow else "**no**")


def batch_table(res: dict, out: list[str]) -> None:
    rows = [r for r in res["batch"] if "median_s" in r and r.get("check", "").startswith(("ok", "ref"))]
    out += ["## Batch, N = {:,} float64".format(rows[0]["n"] if rows else 0), "",
            "| op | floor ms | xyzw ms (× floor) | xyzw-numpy ms | fastest peer | peer ms (× floor) | xyzw / peer "
            "| numpy path faster than scipy, pytransform3d, pyrr (the fastest of them, ms) |",
            "|---|---:|---:|---:|---|---:|---:|:---:|"]  # fmt: skip
    ops = dict.fromkeys(r["op"] for r in rows)
    for op in ops:
        rs = [r for r in rows if r["op"] == op]
        floor = rs[0]["floor_s"]
        mine = {r["impl"]: r["median_s"] for r in rs if r["impl"] in XYZW}
        if any(r["impl"].endswith("(assume_valid)") for r in peers_of(rs)):
            # like with like: the fastest peer here skips its checks, so do these xyzw entries
            for impl in XYZW:
                unchecked = next((r["median_s"] for r in rs if r["impl"] == f"{impl}(assume_valid)"), None)
                if unchecked is not None:
                    mine[impl] = unchecked
        peers = [r for r in rs if _is_peer(r["impl"])]
        if not peers or "xyzw" not in mine:
            continue
        best = min(peers, key=lambda r: r["median_s"])
        slow = [r for r in peers if r["impl"].split("(")[0].split("-")[0] in SLOW_PEERS]
        numpy_only = mine.get("xyzw-numpy")
        beats_numpy = verdict(numpy_only, slow)
        if slow:  # the one to beat, so that a "no" says by how much
            quickest = min(slow, key=lambda r: r["median_s"])
            beats_numpy += f" ({quickest['impl']} {quickest['median_s'] * 1e3:.1f})"
        out.append(
            f"| {op} | {floor * 1e3:.2f} | {mine['xyzw'] * 1e3:.2f} ({mine['xyzw'] / floor:.1f}) | "
            f"{(numpy_only or float('nan')) * 1e3:.2f} | "
            f"{best['impl']} | {best['median_s'] * 1e3:.2f} ({best['median_s'] / floor:.1f}) | "
            f"{mine['xyzw'] / best['median_s']:.2f} | {beats_numpy} |"
        )


def scalar_table(res: dict, out: list[str]) -> None:
    rows = [r for r in res["scalar"] if "ns" in r and not r["op"].startswith("_")]
    ops = dict.fromkeys(r["op"] for r in rows)
    out += ["", "## Scalar: one value per call through the public API, ns per call", "",
            "| op | xyzw ns | PyGLM ns | xyzw / PyGLM | fastest of scipy, pyrr, transforms3d, pytransform3d, spatialmath | its ns | xyzw faster |",
            "|---|---:|---:|---:|---|---:|:---:|"]  # fmt: skip
    for op in ops:
        rs = {r["impl"]: r["ns"] for r in rows if r["op"] == op and r.get("check", "ok").startswith(("ok", "ref"))}
        if "xyzw" not in rs:
            continue
        glm = next((v for k, v in rs.items() if k.lower().startswith("pyglm")), None)
        others = {k: v for k, v in rs.items() if k.split("(")[0].split("-")[0].lower() in SCALAR_PEERS}
        best = min(others.items(), key=lambda kv: kv[1]) if others else None
        mine = rs["xyzw"]
        glm_txt = "–" if glm is None else f"{glm:.0f}"
        ratio_txt = "–" if glm is None else f"{mine / glm:.1f}"
        if best is None:
            out.append(f"| {op} | {mine:.0f} | {glm_txt} | {ratio_txt} | – | – | – |")
        else:
            faster = "yes" if mine < best[1] else "**no**"
            out.append(f"| {op} | {mine:.0f} | {glm_txt} | {ratio_txt} | {best[0]} | {best[1]:.0f} | {faster} |")


def listed_table(res: dict, out: list[str]) -> None:
    """The single-value operations the ahead-of-time issue lists, against PyGLM (bench/listed_ops.py)."""
    out += ["", "## The listed single-value operations against PyGLM, ns per call (`bench/listed_ops.py`)", "",
            "| op | xyzw ns | PyGLM ns | xyzw / PyGLM |", "|---|---:|---:|---:|"]  # fmt: skip
    for r in res["listed"]:
        out.append(f"| {r['op']} | {r['xyzw_ns']:.0f} | {r['pyglm_ns']:.0f} | {r['ratio']:.2f} |")


def batch_met(rows: list[dict]) -> tuple[int, int]:
    """(ops where xyzw is at or below the fastest peer, ops timed against a peer) of one batch run."""
    batch = [r for r in rows if "median_s" in r and r.get("check", "").startswith(("ok", "ref"))]
    ops = dict.fromkeys(r["op"] for r in batch)
    met = total = 0
    for op in ops:
        rs = [r for r in batch if r["op"] == op]
        mine = next((r["median_s"] for r in rs if r["impl"] == "xyzw"), None)
        unchecked = next((r["median_s"] for r in rs if r["impl"] == "xyzw(assume_valid)"), None)
        peers = [r for r in rs if _is_peer(r["impl"])]
        if mine is None or not peers:
            continue
        if any(r["impl"].endswith("(assume_valid)") for r in peers) and unchecked is not None:
            mine = unchecked
        total += 1
        met += mine <= min(r["median_s"] for r in peers)
    return met, total


def targets_table(res: dict, startup: dict | None, out: list[str]) -> None:
    """The ahead-of-time issue's targets, as measured in this run (and by bench/startup_memory.py)."""
    met, total = batch_met(res["batch"])
    scalar = [r for r in res["scalar"] if "ns" in r and not r["op"].startswith("_")]
    s_ops = dict.fromkeys(r["op"] for r in scalar)
    beats = s_total = 0
    glm = []
    for op in s_ops:
        rs = {r["impl"]: r["ns"] for r in scalar if r["op"] == op and r.get("check", "ok").startswith(("ok", "ref"))}
        if "xyzw" not in rs:
            continue
        others = [v for k, v in rs.items() if k.split("(")[0].split("-")[0].lower() in SCALAR_PEERS]
        if others:
            s_total += 1
            beats += rs["xyzw"] < min(others)
        g = next((v for k, v in rs.items() if k.lower().startswith("pyglm")), None)
        if g is not None:
            glm.append((op, rs["xyzw"] / g))
    out += ["", "## Targets", "", "| target | goal | this run |", "|---|---|---|"]
    runs = f"{met}/{total} (N = {res['batch'][0]['n']:,})" if res["batch"] else f"{met}/{total}"
    if res.get("batch_second"):
        met2, total2 = batch_met(res["batch_second"])
        runs += f"; {met2}/{total2} (N = {res['batch_second'][0]['n']:,})"
    out.append(f"| batch ops at or below the fastest peer, extension only (no numba) | 16/16 | {runs} |")
    out.append(f"| scalar ops faster than scipy, pyrr, transforms3d, pytransform3d, spatialmath | all | {beats}/{s_total} |")
    if res.get("listed"):
        listed = [r for r in res["listed"] if not r["op"].startswith("look_at")]
        worst = max(listed, key=lambda r: r["ratio"])
        met_listed = sum(r["ratio"] <= 2.0 for r in listed)
        out.append(
            f"| the listed single-value ops vs PyGLM | ≤ 2× each | {met_listed}/{len(listed)} (worst {worst['op']}, {worst['ratio']:.2f}×) |"
        )
        for r in res["listed"]:
            if r["op"].startswith("look_at"):
                out.append(f"| `look_at` of one camera vs PyGLM | ≤ 5× | {r['ratio']:.2f}× |")
    if glm:
        worst = max(glm, key=lambda x: x[1])
        out.append(
            f"| every scalar op of the peers bench vs PyGLM (not a target) | – | {min(x[1] for x in glm):.1f}× to {worst[1]:.1f}× ({worst[0]}) |"
        )
    if startup:
        out.append(
            f"| `import xyzw` (from bytecode, as installed) | ≤ 100 ms | {startup['import_ms']} ms (NumPy {startup['import_numpy_ms']} ms of it) |"
        )
        out.append(
            f"| first call of each op in a new process, empty HOME, over its second call | ≤ 5 ms | at most {startup['first_call_extra_ms_max']} ms |"
        )
        out.append(
            f"| a script of 8 ops on 10⁶ elements, cold over warm | ≤ 1.2× | {startup['cold_over_warm']}× "
            f"({startup['script_of_8_cold_ms']} ms against {startup['script_of_8_warm_ms']} ms) |"
        )
        out.append(f"| files written under HOME by computing | none | {len(startup['files_written_under_home'])} |")


def render(res: dict, n: int, startup: dict | None) -> str:
    env = res.get("env", {})
    out = [
        "# Performance",
        "",
        "Generated by `bench/run.py` from its results file (`bench/results.json`; `--render` regenerates this page from it).",
        f"N = {n:,}: {env.get('machine') or platform.processor() or platform.machine()}"
        f"{' (' + env['cpu'] + ')' if env.get('cpu') else ''}, {env.get('cpu_count', '?')} cores, "
        f"Python {env.get('python') or platform.python_version()}; single-thread copy bandwidth {res.get('bandwidth_floor_gbs', 0):.1f} GB/s. "
        "Every output is checked against a NumPy reference before it is timed. Absolute times drift between runs; the ratios are the point. "
        f"Each batch time is the median of {res.get('merged_from', 1)} runs' medians, the runs of the two N alternating. "
        "`xyzw` is the compiled extension built with the package; `xyzw-numpy` the NumPy path that runs without it (`XYZW_PURE=1`).",
        "",
    ]
    batch_table(res, out)
    if res.get("batch_second"):  # the same ops at a second N, in the same run
        batch_table({"batch": res["batch_second"]}, out)
    scalar_table(res, out)
    if res.get("listed"):
        listed_table(res, out)
    targets_table(res, startup, out)
    return "\n".join(out) + "\n"


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--n", type=int, default=1_000_000)
    ap.add_argument("--repeats", type=int, default=5)
    ap.add_argument("--second-n", type=int, default=300_000, help="the batch ops again at this N, in the same run (0: not)")
    ap.add_argument("--rounds", type=int, default=3,
                    help="batch runs per N; each time is the median of the runs' medians and the floor's bandwidth the "
                    "median of theirs (peers_bench.merge_runs), as this machine's speed drifts within a run")  # fmt: skip
    ap.add_argument("--results", default=None, help="keep the raw results in this file (bench/results.json makes docs/performance.md)")
    ap.add_argument("--render", default=None, help="no run: make the page from this results file")
    ap.add_argument("--startup", default=None, help="bench/startup_memory.py's report (JSON) to add to the targets")
    ap.add_argument("--out", default=None, help="also write the page to this markdown file (docs/performance.md)")
    a = ap.parse_args()
    if a.render:
        res = json.loads(Path(a.render).read_text())
    else:
        with tempfile.TemporaryDirectory() as d:
            js = Path(d) / "res.json"
            bench = [sys.executable, str(HERE / "peers_bench.py"), "--plugin", str(HERE / "xyzw_plugin.py")]

            def one(regime: str, n: int) -> dict:
                cmd = [*bench, "--regime", regime, "-n", str(n), "--repeats", str(a.repeats), "--json", str(js)]
                subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL)
                return json.loads(js.read_text())  # type: ignore[no-any-return]

            # the two N alternate, round after round, so that a slow spell of the machine reaches both
            firsts, seconds = [], []
            for k in range(a.rounds):
                firsts.append(one("all" if k == 0 else "batch", a.n))
                if a.second_n:
                    seconds.append(one("batch", a.second_n))
            res = merge_runs(firsts)
            if seconds:
                res["batch_second"] = merge_runs(seconds)["batch"]
            subprocess.run([sys.executable, str(HERE / "listed_ops.py"), "--json", str(js)], check=True, stdout=subprocess.DEVNULL)
            res["listed"] = json.loads(js.read_text())
        res.setdefault("env", {}).update(
            {"machine": platform.processor() or platform.machine(), "python": platform.python_version(), "n": a.n}
        )
        if a.results:
            Path(a.results).write_text(json.dumps(res, indent=1))
    startup = json.loads(Path(a.startup).read_text()) if a.startup else None
    text = render(res, res.get("env", {}).get("n", a.n), startup)
    print(text)
    if a.out:
        Path(a.out).write_text(text)


if __name__ == "__main__":
    main()
