"""The ``xyzw`` command: demo, convert, transform, render, explain.

Every failure is one line on stderr naming what was wrong, and a non-zero
exit status (2 for usage errors, 1 for everything else) — never a traceback.
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path
from typing import Any

import numpy as np

from xyzw.interop.expr import parse_number

REPRESENTATIONS = ("euler", "quat-wxyz", "quat-xyzw", "matrix", "axis-angle", "rotvec")
WIDTH = {"quat-wxyz": 4, "quat-xyzw": 4, "matrix": 9, "axis-angle": 4, "rotvec": 3, "euler": 3}


class CliError(Exception):
    """A user-facing error of the command line."""


class _Parser(argparse.ArgumentParser):
    def error(self, message: str) -> Any:  # argparse's own message, one line, exit 2
        self.exit(2, f"{self.prog}: error: {message}\n")


def _num(text: str) -> float:
    try:
        return parse_number(text)
    except Exception:
        raise argparse.ArgumentTypeError(f"not a number or angle: {text!r} (examples: 1.5, -2e-3, 30deg, pi/2)") from None


class _Ordered(argparse.Action):
    """Collect transform steps in the order they appear on the command line."""

    def __call__(self, parser: argparse.ArgumentParser, ns: argparse.Namespace, values: Any, option: str | None = None) -> None:
        steps = getattr(ns, "steps", None) or []
        steps.append((self.dest, values))
        ns.steps = steps


def build_parser() -> argparse.ArgumentParser:
    p = _Parser(prog="xyzw", description="3D math for graphics, games and robotics. Angles accept 30deg, 0.5rad, pi/2.")
    sub = p.add_subparsers(dest="command", required=True, parser_class=_Parser)

    d = sub.add_parser("demo", help="render the built-in scene, animate gimbal lock, print the matrices of each stage")
    d.add_argument("--out", default="xyzw-demo", help="folder for demo.png and gimbal.gif (default: ./xyzw-demo)")
    d.add_argument("--frames", type=int, default=36, help="frames of the gimbal animation")

    c = sub.add_parser("convert", help="convert rotations between representations")
    c.add_argument("--from", dest="src", required=True, choices=REPRESENTATIONS)
    c.add_argument("--to", dest="dst", choices=(*REPRESENTATIONS, "all"), default="all")
    c.add_argument("--seq", help="Euler sequence of --from euler, e.g. YXZ")
    c.add_argument("--frame", choices=("intrinsic", "extrinsic"), help="Euler frame of --from euler")
    c.add_argument("--to-seq", help="Euler sequence of the output (default: --seq, else ZYX)")
    c.add_argument("--to-frame", choices=("intrinsic", "extrinsic"), help="Euler frame of the output (default: --frame, else intrinsic)")
    c.add_argument("--input", help="read many values: a .csv, .npy or '-' for CSV text on stdin")
    c.add_argument("--degrees", action="store_true", help="print angles in degrees")
    fmt = c.add_mutually_exclusive_group()
    fmt.add_argument("--json", action="store_true")
    fmt.add_argument("--latex", action="store_true")
    c.add_argument("values", nargs="*", type=_num, help="the components of one value")

    t = sub.add_parser("transform", help="apply a transform chain to a point cloud or mesh file")
    t.add_argument("input", help="input file (.npy .csv .xyz, or .ply .obj .stl with trimesh)")
    t.add_argument("output", help="output file (written atomically)")
    t.add_argument("--translate", nargs=3, type=_num, action=_Ordered, metavar=("X", "Y", "Z"))
    for ax in "xyz":
        t.add_argument(f"--rotate-{ax}", type=_num, action=_Ordered, metavar="ANGLE")
    t.add_argument("--rotate-axis", nargs=4, type=_num, action=_Ordered, metavar=("AX", "AY", "AZ", "ANGLE"))
    t.add_argument("--scale", nargs="+", type=_num, action=_Ordered, metavar="S")
    t.add_argument("--matrix", action=_Ordered, metavar="FILE", help="a 4x4 matrix (.npy or text)")
    t.add_argument("--in-place", action="store_true", help="allow OUTPUT to be INPUT")
    t.add_argument("--chunk", type=int, default=1_000_000, help="rows per chunk when streaming")
    t.add_argument("--progress", action=argparse.BooleanOptionalAction, default=None)
    t.add_argument("--dask", action="store_true", help="run the chunks as Dask tasks (.npy in and out; needs xyzw[dask])")
    t.add_argument("--scheduler", metavar="ADDRESS", help="a dask.distributed scheduler, e.g. tcp://host:8786 (implies --dask)")

    r = sub.add_parser("render", help="render a mesh file (or cube, sphere, torus, aeroplane) to PNG or SVG")
    r.add_argument("mesh")
    r.add_argument("--eye", nargs=3, type=_num, default=[3.0, 2.0, 4.0])
    r.add_argument("--target", nargs=3, type=_num, default=[0.0, 0.0, 0.0])
    r.add_argument("--up", nargs=3, type=_num, default=[0.0, 1.0, 0.0])
    r.add_argument("--fov", type=_num, default=np.radians(50), help="vertical field of view (default 50deg)")
    r.add_argument("--size", nargs=2, type=int, default=[640, 480], metavar=("W", "H"))
    r.add_argument("--wireframe", action="store_true")
    r.add_argument("-o", "--output", required=True, help="view.png or view.svg")

    e = sub.add_parser("explain", help="explain a transform expression such as 'T(1,2,3) Ry(90deg) S(2)'")
    e.add_argument("expression")
    e.add_argument("--latex", action="store_true")
    return p


def main(argv: list[str] | None = None) -> int:
    parser = build_parser()
    args = parser.parse_args(argv)
    try:
        if args.command == "demo":
            from xyzw.apps.demo import run_cli

            run_cli(Path(args.out), frames=args.frames)
        elif args.command == "convert":
            _convert(args)
        elif args.command == "transform":
            _transform(args)
        elif args.command == "render":
            _render(args)
        elif args.command == "explain":
            _explain(args)
        return 0
    except KeyboardInterrupt:
        print(f"xyzw {args.command}: interrupted", file=sys.stderr)
        return 130
    except BrokenPipeError:
        return 1
    except Exception as exc:
        msg = str(exc).strip().splitlines()[0] if str(exc).strip() else type(exc).__name__
        print(f"xyzw {args.command}: error: {msg}", file=sys.stderr)
        return 1


# --- convert ------------------------------------------------------------------------------------
def _read_values(args: argparse.Namespace) -> Any:
    if args.input is not None and args.values:
        raise CliError("give values on the command line or --input, not both")
    if args.input is None:
        if not args.values:
            raise CliError(f"no value given: --from {args.src} takes {WIDTH[args.src]} numbers")
        a = np.asarray(args.values, dtype=float)[None]
    elif args.input == "-":
        text = sys.stdin.read()
        rows = [line.replace(",", " ").split() for line in text.splitlines() if line.strip() and not line.startswith("#")]
        try:
            a = np.array([[parse_number(v) for v in r] for r in rows], dtype=float)
        except Exception:
            raise CliError("stdin: expected rows of numbers separated by commas or spaces") from None
    else:
        from xyzw.apps.io import read_point_chunks  # noqa: F401 - format errors come from the shared readers

        p = Path(args.input)
        if p.suffix.lower() == ".npy":
            try:
                a = np.load(p, allow_pickle=False)
            except (OSError, ValueError) as exc:
                raise CliError(f"{p.name}: not a readable .npy file ({exc})") from None
        else:
            try:
                a = np.loadtxt(p, delimiter="," if p.suffix.lower() == ".csv" else None, ndmin=2)
            except (OSError, ValueError) as exc:
                raise CliError(f"{p.name}: {exc}") from None
    a = np.atleast_2d(a)
    want = WIDTH[args.src]
    if a.shape[-1] != want:
        raise CliError(f"--from {args.src} takes {want} numbers per value, got {a.shape[-1]}")
    if not np.isfinite(a).all():
        raise CliError("values must be finite (found NaN or inf)")
    return a


def _to_rotation(src: str, a: Any, args: argparse.Namespace) -> Any:
    from xyzw.types.euler import Euler
    from xyzw.types.rotation import Rotation

    if src == "euler":
        if not args.seq or not args.frame:
            raise CliError("--from euler needs --seq (e.g. YXZ) and --frame (intrinsic or extrinsic)")
        return Euler(a, args.seq, frame=args.frame).to_rotation()
    if src == "quat-wxyz":
        return Rotation.from_quat_wxyz(a)
    if src == "quat-xyzw":
        return Rotation.from_quat_xyzw(a)
    if src == "matrix":
        return Rotation.from_matrix(a.reshape(-1, 3, 3))
    if src == "axis-angle":
        return Rotation.from_axis_angle(a[:, :3], a[:, 3])
    return Rotation.from_rotvec(a)


def _represent(r: Any, dst: str, args: argparse.Namespace) -> Any:
    k = 180 / np.pi if args.degrees else 1.0
    if dst == "euler":
        seq = args.to_seq or args.seq or "ZYX"
        frame = args.to_frame or args.frame or "intrinsic"
        return r.as_euler(seq, frame=frame).angles * k
    if dst == "quat-wxyz":
        return r.as_quat_wxyz(canonical=True)
    if dst == "quat-xyzw":
        return r.as_quat_xyzw(canonical=True)
    if dst == "matrix":
        return r.as_matrix()
    if dst == "axis-angle":
        axis, angle = r.as_axis_angle()
        return np.concatenate([axis, (angle * k)[..., None]], axis=-1)
    return r.as_rotvec() * k


def _convert(args: argparse.Namespace) -> None:
    a = _read_values(args)
    r = _to_rotation(args.src, a, args)
    targets = REPRESENTATIONS if args.dst == "all" else (args.dst,)
    out = {t: np.asarray(_represent(r, t, args)) for t in targets}
    if args.json:
        rows = [{t: np.round(out[t][i], 15).tolist() for t in targets} for i in range(len(a))]
        print(json.dumps(rows if len(rows) > 1 else rows[0], indent=None))
        return
    from xyzw.arrays.format import latex_array

    for i in range(len(a)):
        if len(a) > 1:
            print(f"# {i}")
        for t in targets:
            v = out[t][i]
            if args.latex:
                print(f"{t}: {latex_array(v)}")
            else:
                label = t
                if t == "euler":
                    label = f"euler {args.to_seq or args.seq or 'ZYX'} {args.to_frame or args.frame or 'intrinsic'}"
                text = np.array2string(
                    np.round(np.asarray(v), 12) + 0.0, precision=10, suppress_small=True, separator=", ", max_line_width=200
                )
                print(f"{label:>26}: {text}")


# --- transform ----------------------------------------------------------------------------------
def _read_matrix(path: str) -> Any:
    p = Path(path)
    try:
        m = (
            np.load(p, allow_pickle=False)
            if p.suffix.lower() == ".npy"
            else np.loadtxt(p, delimiter="," if p.suffix.lower() == ".csv" else None)
        )
    except (OSError, ValueError) as exc:
        raise CliError(f"--matrix {p.name}: {exc}") from None
    m = np.asarray(m, dtype=float)
    if m.shape != (4, 4):
        raise CliError(f"--matrix {p.name}: expected a 4x4 matrix, got shape {m.shape}")
    return m


def chain_from_steps(steps: list[tuple[str, Any]]) -> Any:
    """The transform of the CLI steps, the first given applied first."""
    from xyzw.types.rotation import Rotation
    from xyzw.types.transform import Transform

    T = Transform.identity()
    for kind, v in steps:
        if kind == "translate":
            step = Transform.from_translation(v)
        elif kind in ("rotate_x", "rotate_y", "rotate_z"):
            step = getattr(Transform, f"from_rotation_{kind[-1]}")(v)
        elif kind == "rotate_axis":
            step = Transform.from_rotation(Rotation.from_axis_angle(v[:3], v[3]))
        elif kind == "scale":
            if len(v) not in (1, 3):
                raise CliError(f"--scale takes 1 or 3 numbers, got {len(v)}")
            step = Transform.from_scaling(v[0] if len(v) == 1 else v)
        else:
            step = Transform.from_matrix(_read_matrix(v))
        T = step.compose(T)
    return T


def _transform(args: argparse.Namespace) -> None:
    from xyzw.apps import io

    src, dst = Path(args.input), Path(args.output)
    if not src.exists():
        raise CliError(f"input file not found: {src}")
    if src.resolve() == dst.resolve() and not args.in_place:
        raise CliError("OUTPUT is the INPUT file; pass --in-place to overwrite it")
    steps = getattr(args, "steps", None) or []
    if not steps:
        raise CliError("no transform given: use --translate, --rotate-x/y/z, --rotate-axis, --scale or --matrix")
    if args.chunk <= 0:
        raise CliError(f"--chunk must be positive, got {args.chunk}")
    T = chain_from_steps(steps)
    s_suffix, d_suffix = src.suffix.lower(), dst.suffix.lower()
    if s_suffix in io.MESH_SUFFIXES or d_suffix in io.MESH_SUFFIXES:
        if s_suffix not in io.MESH_SUFFIXES or d_suffix not in io.MESH_SUFFIXES:
            raise CliError("meshes (.ply .obj .stl) convert only to meshes")
        mesh = io.read_mesh(src)
        normals = np.asarray(mesh.vertex_normals) if len(mesh.faces) else None
        mesh.vertices = T.apply_points(np.asarray(mesh.vertices))
        if normals is not None:
            n = T.apply_normals(normals)  # the inverse-transpose keeps them perpendicular to the surface
            mesh.vertex_normals = n / np.maximum(np.linalg.norm(n, axis=1, keepdims=True), 1e-300)
        io.write_mesh(mesh, dst)
        return

    if args.dask or args.scheduler:
        if s_suffix != ".npy" or d_suffix != ".npy":
            raise CliError("--dask reads and writes .npy point files; convert text files with a plain `xyzw transform` first")
        from xyzw.apps import chunked

        try:
            chunked.transform_npy(src, dst, T, chunk=args.chunk, scheduler=args.scheduler)
        except OSError as exc:  # an unreachable scheduler
            raise CliError(f"cannot reach the Dask scheduler {args.scheduler!r}: {exc}") from None
        return

    def apply(rows: Any) -> Any:
        out = np.empty_like(rows)
        out[:, :3] = T.apply_points(rows[:, :3])
        if rows.shape[1] == 6:
            out[:, 3:] = T.apply_normals(rows[:, 3:])
        return out

    io.transform_point_file(src, dst, apply, chunk=args.chunk, progress=args.progress)


# --- render -----------------------------------------------------------------------------------
def _render(args: argparse.Namespace) -> None:
    from xyzw.apps import render as rd
    from xyzw.types.camera import Camera, Projection, Viewport

    builtin: dict[str, Any] = {"cube": rd.cube, "sphere": rd.uv_sphere, "torus": rd.torus, "aeroplane": rd.aeroplane}
    if args.mesh in builtin:
        mesh = builtin[args.mesh]()
    else:
        from xyzw.apps import io

        m = io.read_mesh(args.mesh)
        mesh = rd.Mesh(np.asarray(m.vertices), np.asarray(m.faces))
    w, h = args.size
    if w <= 0 or h <= 0:
        raise CliError(f"--size must be positive, got {w} {h}")
    cam = Camera.look_at(args.eye, args.target, args.up, forward="-z")
    proj = Projection.perspective(args.fov, w / h, 0.01 * _dist(args), 100 * _dist(args), forward="-z", depth_range=(-1, 1))
    scene = rd.Scene(cam, proj, Viewport(w, h))
    scene.add(mesh)
    out = Path(args.output)
    if out.suffix.lower() not in (".png", ".svg"):
        raise CliError(f"-o must end in .png or .svg, got {out.name!r}")
    scene.save(out, mode="wireframe" if args.wireframe else "flat")
    print(f"wrote {out}")


def _dist(args: argparse.Namespace) -> float:
    return float(np.linalg.norm(np.subtract(args.eye, args.target))) or 1.0


# --- explain ---------------------------------------------------------------------------------
def _explain(args: argparse.Namespace) -> None:
    from xyzw.interop.display import explain

    print(explain(args.expression, latex=args.latex))


if __name__ == "__main__":
    raise SystemExit(main())
