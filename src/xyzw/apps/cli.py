"""The ``xyzw`` command: demo, convert, transform, render, explain.

Every failure is one line on stderr naming what was wrong, and a non-zero
exit status (2 for usage errors, 1 for everything else) — never a traceback.
"""

from __future__ import annotations

import argparse
import contextlib
import json
import signal
import sys
import threading
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import numpy as np

from xyzw.interop.expr import ExpressionError, Quantity, parse_number, parse_quantity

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


def _quantity(text: str) -> Quantity:
    """A number with its unit as written: angles are resolved later, once --degrees / --radians are known."""
    try:
        return parse_quantity(text)
    except Exception:
        raise argparse.ArgumentTypeError(f"not a number or angle: {text!r} (examples: 1.5, -2e-3, 30deg, pi/2)") from None


def _angle(q: Quantity, args: argparse.Namespace, what: str) -> float:
    """An angle of the command line in radians: a bare number is in degrees with --degrees, else radians,
    where a bare one above 2π is refused unless --radians is given."""
    try:
        return q.angle(degrees=getattr(args, "degrees", False), radians=getattr(args, "radians", False), what=what)
    except ExpressionError as exc:
        raise CliError(str(exc)) from None


def _plain(q: Quantity, what: str) -> float:
    try:
        return q.plain(what)
    except ExpressionError as exc:
        raise CliError(str(exc)) from None


def _unit_flags(p: argparse.ArgumentParser, degrees_help: str) -> None:
    g = p.add_mutually_exclusive_group()
    g.add_argument("--degrees", action="store_true", help=degrees_help)
    g.add_argument("--radians", action="store_true", help="angles without a unit are radians, even above 2π (a bare angle above 2π is refused otherwise)")


class _Ordered(argparse.Action):
    """Collect transform steps in the order they appear on the command line."""

    def __call__(self, parser: argparse.ArgumentParser, ns: argparse.Namespace, values: Any, option: str | None = None) -> None:
        steps = getattr(ns, "steps", None) or []
        steps.append((self.dest, values))
        ns.steps = steps


def build_parser() -> argparse.ArgumentParser:
    p = _Parser(prog="xyzw", description="3D math for graphics, games and robotics. Angles accept 30deg, 0.5rad, pi/2.")
    p.add_argument("--version", action="version", version=f"xyzw {_version()}")
    sub = p.add_subparsers(dest="command", required=True, parser_class=_Parser)

    d = sub.add_parser("demo", help="render the built-in scene, animate gimbal lock, print the matrices of each stage")
    d.add_argument("--out", default="xyzw-demo", help="folder for demo.png and gimbal.gif (default: ./xyzw-demo)")
    d.add_argument("--frames", type=int, default=36, help="frames of the gimbal animation")

    c = sub.add_parser("convert", help="convert rotations between representations")
    c.add_argument("--from", dest="src", required=True, choices=REPRESENTATIONS)
    c.add_argument("--to", dest="dst", choices=(*REPRESENTATIONS, "all"), default="all")
    c.add_argument("--seq", help="Euler sequence of --from euler, e.g. YXZ")
    c.add_argument("--frame", choices=("intrinsic", "extrinsic"), help="Euler frame of --from euler")
    c.add_argument("--to-seq", help="Euler sequence of --to euler (required with it; --to all shows Euler angles when --to-seq/--to-frame or --from euler give a convention)")
    c.add_argument("--to-frame", choices=("intrinsic", "extrinsic"), help="Euler frame of --to euler (required with it)")
    c.add_argument("--input", help="read many values: a .csv, .npy or '-' for CSV text on stdin")
    _unit_flags(c, "angles read and printed in degrees (those written with deg or rad keep their unit)")
    fmt = c.add_mutually_exclusive_group()
    fmt.add_argument("--json", action="store_true")
    fmt.add_argument("--latex", action="store_true")
    c.add_argument("values", nargs="*", type=_quantity, help="the components of one value")

    t = sub.add_parser("transform", help="apply a transform chain to a point cloud or mesh file")
    t.add_argument("input", help="input file (.npy .csv .xyz, or .ply .obj .stl with trimesh)")
    t.add_argument("output", help="output file (written atomically)")
    t.add_argument("--translate", nargs=3, type=_num, action=_Ordered, metavar=("X", "Y", "Z"))
    for ax in "xyz":
        t.add_argument(f"--rotate-{ax}", type=_quantity, action=_Ordered, metavar="ANGLE")
    t.add_argument("--rotate-axis", nargs=4, type=_quantity, action=_Ordered, metavar=("AX", "AY", "AZ", "ANGLE"))
    _unit_flags(t, "angles without a unit are degrees")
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
    r.add_argument("--fov", type=_quantity, default=Quantity(float(np.radians(50)), "deg", "50deg"), help="vertical field of view (default 50deg)")
    _unit_flags(r, "angles without a unit are degrees")
    r.add_argument("--size", nargs="+", default=["640", "480"], metavar="W H", help="W H or WxH pixels (default 640 480)")
    r.add_argument("--max-memory", metavar="SIZE", help="refuse an image whose estimated memory exceeds SIZE (e.g. 2G; default half the available memory)")
    r.add_argument("--wireframe", action="store_true")
    r.add_argument("-o", "--output", required=True, help="view.png or view.svg")

    e = sub.add_parser("explain", help="explain a transform expression such as 'T(1,2,3) Ry(90deg) S(2)'")
    e.add_argument("expression")
    e.add_argument("--latex", action="store_true")
    _unit_flags(e, "angles without a unit are degrees")

    x = sub.add_parser("explore", help="open the interactive explorer in the browser (a local page on 127.0.0.1; extra `explore`)")
    x.add_argument("--port", type=_port, default=8765, help="port on 127.0.0.1 (default 8765)")
    x.add_argument("--no-browser", action="store_true", help="serve the page without opening a browser")
    return p


def _port(text: str) -> int:
    try:
        port = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a port number 1-65535, got {text!r}") from None
    if not 0 < port < 65536:
        raise argparse.ArgumentTypeError(f"expected a port number 1-65535, got {port}")
    return port


def _version() -> str:
    from importlib.metadata import PackageNotFoundError, version

    try:
        return version("xyzw")
    except PackageNotFoundError:
        return "unknown (not installed)"


def _unknown_option(parser: argparse.ArgumentParser, argv: list[str]) -> str | None:
    """The message for an option the chosen command does not have, with the nearest one it does."""
    import difflib

    sub = next((a for a in parser._actions if isinstance(a, argparse._SubParsersAction)), None)
    words = [w for w in argv]
    command = next((w for w in words if not w.startswith("-")), None)
    if sub is None or command not in sub.choices:
        return None
    cmd = sub.choices[command]
    known = [o for o in cmd._option_string_actions if o.startswith("--")]
    for w in words[words.index(command) + 1 :]:
        if w == "--":
            break
        if not w.startswith("--"):
            continue
        name = w.split("=", 1)[0]
        if name in known or sum(o.startswith(name) for o in known) == 1:  # argparse takes unique prefixes
            continue
        near = difflib.get_close_matches(name, known, n=1, cutoff=0.6)
        hint = f"; did you mean {near[0]}?" if near else f"; `xyzw {command} --help` lists them"
        return f"xyzw {command}: error: unknown option {name}{hint}"
    return None


class Terminated(BaseException):
    """SIGTERM or SIGHUP, raised in the main thread so that every ``finally`` runs (temporary files go)."""

    def __init__(self, signum: int) -> None:
        super().__init__(signum)
        self.signum = signum


def _raise_terminated(signum: int, frame: Any) -> None:
    raise Terminated(signum)


@contextlib.contextmanager
def _cleanup_on_termination() -> Iterator[None]:
    """SIGTERM and SIGHUP unwind the command as Ctrl-C does (in the main thread only; restored after)."""
    if threading.current_thread() is not threading.main_thread():
        yield
        return
    wanted = [getattr(signal, n) for n in ("SIGTERM", "SIGHUP") if hasattr(signal, n)]
    before = {s: signal.signal(s, _raise_terminated) for s in wanted}
    try:
        yield
    finally:
        for s, h in before.items():
            signal.signal(s, h)


def main(argv: list[str] | None = None) -> int:
    parser = build_parser()
    words = sys.argv[1:] if argv is None else list(argv)
    unknown = _unknown_option(parser, words)
    if unknown is not None:
        print(unknown, file=sys.stderr)
        return 2
    args = parser.parse_args(words)
    with _cleanup_on_termination():
        return _run(args)


def _run(args: argparse.Namespace) -> int:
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
        elif args.command == "explore":
            _explore(args)
        return 0
    except KeyboardInterrupt:
        print(f"xyzw {args.command}: interrupted", file=sys.stderr)
        return 130
    except Terminated as t:
        print(f"xyzw {args.command}: terminated by signal {t.signum}", file=sys.stderr)
        return 128 + t.signum
    except BrokenPipeError:
        return 1
    except Exception as exc:
        msg = str(exc).strip().splitlines()[0] if str(exc).strip() else type(exc).__name__
        print(f"xyzw {args.command}: error: {msg}", file=sys.stderr)
        return 1


# --- explore ------------------------------------------------------------------------------------
def _explore(args: argparse.Namespace) -> None:
    import socket

    from xyzw.apps.explore import server

    server.require()
    with socket.socket() as probe:  # a port in use is one line, not the server's traceback
        try:
            probe.bind((server.HOST, args.port))
        except OSError as exc:
            raise CliError(f"cannot listen on {server.HOST}:{args.port}: {exc.strerror or exc}; choose another with --port") from None
    server.serve(args.port, open_browser=not args.no_browser)


# --- convert ------------------------------------------------------------------------------------
def _read_values(args: argparse.Namespace) -> Any:
    if args.input is not None and args.values:
        raise CliError("give values on the command line or --input, not both")
    if args.input is None:
        if not args.values:
            raise CliError(f"no value given: --from {args.src} takes {WIDTH[args.src]} numbers")
        if len(args.values) != WIDTH[args.src]:
            raise CliError(f"--from {args.src} takes {WIDTH[args.src]} numbers per value, got {len(args.values)}")
        return np.array([_resolve(args.src, args.values, args)], dtype=np.float64)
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
        if not p.is_file():
            raise CliError(f"--input file not found: {p}")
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
    quantities = [[Quantity(float(v), None, f"{v:g}") for v in row] for row in a]
    return np.array([_resolve(args.src, q, args) for q in quantities], dtype=np.float64).reshape(len(quantities), want)


ANGLES = {"euler": (0, 1, 2), "axis-angle": (3,), "rotvec": (0, 1, 2)}  # which numbers of a representation are angles


def _resolve(src: str, values: list[Quantity], args: argparse.Namespace) -> list[float]:
    """One value's numbers: its angles in radians (--degrees, units and the 2π rule), the rest as given."""
    angles = ANGLES.get(src, ())
    out = []
    for i, q in enumerate(values):
        if i not in angles:
            out.append(_plain(q, f"--from {src} number"))
        elif src == "rotvec":  # a rotation vector's length is its angle: the units apply to each component
            if q.unit is None and args.degrees:
                out.append(float(np.radians(q.value)))
            else:
                out.append(q.value)
        else:
            out.append(_angle(q, args, f"--from {src} angle"))
    bare = src == "rotvec" and not args.degrees and not args.radians and all(q.unit is None for q in values)
    if bare and float(np.linalg.norm(out)) > 2 * np.pi:
        text = " ".join(q.text for q in values)
        raise CliError(f"the rotation vector {text} has no unit and turns by more than 2π radians: did you mean --degrees? (give --radians if radians are meant)")
    return out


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


def _euler_convention(args: argparse.Namespace) -> tuple[str, str] | None:
    """The Euler convention of the output: --to-seq and --to-frame, else (for --to all) the input's."""
    if args.to_seq and args.to_frame:
        return args.to_seq, args.to_frame
    if args.dst == "euler":
        raise CliError("--to euler needs --to-seq (e.g. ZYX) and --to-frame (intrinsic or extrinsic): Euler angles mean nothing without them")
    if args.to_seq or args.to_frame:
        raise CliError("give both --to-seq and --to-frame (or neither)")
    if args.src == "euler":
        return args.seq, args.frame
    return None


def _represent(r: Any, dst: str, args: argparse.Namespace) -> Any:
    k = 180 / np.pi if args.degrees else 1.0
    if dst == "euler":
        conv = _euler_convention(args)
        assert conv is not None
        return r.as_euler(conv[0], frame=conv[1]).angles * k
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
    conv = _euler_convention(args)
    targets = tuple(t for t in REPRESENTATIONS if t != "euler" or conv is not None) if args.dst == "all" else (args.dst,)
    out = {t: np.asarray(_represent(r, t, args)) for t in targets}
    given = " ".join(q.text for q in args.values) if args.values else None  # the input as typed, not canonicalised
    unit = " (degrees)" if args.degrees else ""
    if args.json:
        rows = [{t: np.round(out[t][i], 15).tolist() for t in targets} for i in range(len(a))]
        if given is not None:
            rows[0] = {"input": f"{args.src} {given}{unit}", **rows[0]}
        print(json.dumps(rows if len(rows) > 1 else rows[0], indent=None))
        return
    from xyzw.arrays.format import latex_array

    if given is not None and not args.latex:
        source = f"euler {args.seq.upper()} {args.frame}" if args.src == "euler" else args.src
        print(f"{'input':>26}: {source} {given}{unit}")
    for i in range(len(a)):
        if len(a) > 1:
            print(f"# {i}")
        for t in targets:
            v = out[t][i]
            if args.latex:
                print(f"{t}: {latex_array(v)}")
            else:
                label = t
                if t == "euler" and conv is not None:
                    label = f"euler {conv[0].upper()} {conv[1]}"
                text = np.array2string(
                    np.round(np.asarray(v), 12) + 0.0, precision=10, suppress_small=True, separator=", ", max_line_width=200,
                    prefix=" " * 28,  # continuation lines under the first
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


def chain_from_steps(steps: list[tuple[str, Any]], args: argparse.Namespace | None = None) -> Any:
    """The transform of the CLI steps, the first given applied first (angles as :func:`_angle` reads them)."""
    from xyzw.types.rotation import Rotation
    from xyzw.types.transform import Transform

    units = args if args is not None else argparse.Namespace(degrees=False, radians=False)
    T = Transform.identity()
    for kind, v in steps:
        if kind == "translate":
            step = Transform.from_translation(v)
        elif kind in ("rotate_x", "rotate_y", "rotate_z"):
            theta = _angle(v, units, f"--{kind.replace('_', '-')}") if isinstance(v, Quantity) else v
            step = getattr(Transform, f"from_rotation_{kind[-1]}")(theta)
        elif kind == "rotate_axis":
            nums = [_plain(q, "--rotate-axis axis") if isinstance(q, Quantity) else q for q in v[:3]]
            theta = _angle(v[3], units, "--rotate-axis angle") if isinstance(v[3], Quantity) else v[3]
            if not any(nums):
                raise CliError("--rotate-axis needs a non-zero axis, got 0 0 0")
            step = Transform.from_rotation(Rotation.from_axis_angle(nums, theta))
        elif kind == "scale":
            if len(v) not in (1, 3):
                raise CliError(f"--scale takes 1 or 3 numbers, got {len(v)}")
            if any(x == 0 for x in v):
                raise CliError(f"--scale {' '.join(f'{x:g}' for x in v)} is singular: a zero factor flattens every point onto a plane (and normals cannot follow)")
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
    T = chain_from_steps(steps, args)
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

        if not Path(args.mesh).is_file():
            raise CliError(f"{args.mesh!r} is neither a mesh file nor a built-in model; the built-in models are {', '.join(builtin)}")
        m = io.read_mesh(args.mesh)
        mesh = rd.Mesh(np.asarray(m.vertices), np.asarray(m.faces))
    w, h = _size(args.size)
    from xyzw.apps.render.raster import check_raster_size

    try:
        check_raster_size(w, h, args.max_memory)
    except ValueError as exc:
        raise CliError(str(exc)) from None
    cam = Camera.look_at(args.eye, args.target, args.up, forward="-z")
    fov = _angle(args.fov, args, "--fov")
    if not 0 < fov < np.pi:
        raise CliError(f"--fov must lie between 0 and 180deg, got {args.fov.text}")
    proj = Projection.perspective(fov, w / h, 0.01 * _dist(args), 100 * _dist(args), forward="-z", depth_range=(-1, 1))
    scene = rd.Scene(cam, proj, Viewport(w, h))
    scene.add(mesh)
    out = Path(args.output)
    if out.suffix.lower() not in (".png", ".svg"):
        raise CliError(f"-o must end in .png or .svg, got {out.name!r}")
    scene.save(out, mode="wireframe" if args.wireframe else "flat", max_memory=args.max_memory)
    print(f"wrote {out}")


def _size(tokens: list[str]) -> tuple[int, int]:
    """``W H`` or ``WxH`` as two positive ints."""
    parts = tokens[0].lower().split("x") if len(tokens) == 1 else tokens
    try:
        if len(parts) != 2:
            raise ValueError
        w, h = (int(p) for p in parts)
    except ValueError:
        raise CliError(f"--size takes W H or WxH (whole pixels), got {' '.join(tokens)!r}") from None
    if w <= 0 or h <= 0:
        raise CliError(f"--size must be positive, got {w} {h}")
    return w, h


def _dist(args: argparse.Namespace) -> float:
    return float(np.linalg.norm(np.subtract(args.eye, args.target))) or 1.0


# --- explain ---------------------------------------------------------------------------------
def _explain(args: argparse.Namespace) -> None:
    from xyzw.interop.display import explain

    print(explain(args.expression, latex=args.latex, degrees=args.degrees, radians=args.radians))


if __name__ == "__main__":
    raise SystemExit(main())
