"""Write docs/primer.md: the course walked through, every formula printed by running code.

    .venv/bin/python tools/make_primer.py

The output is doctested with the rest of docs/, so it cannot drift from the code.
"""

from __future__ import annotations

import contextlib
import io
from pathlib import Path

SECTIONS: list[tuple[str, str, list[str]]] = [
    (
        "Setting up",
        "Symbols come from `xyzw.interop.symbolic`; every operation below runs the same kernel as the numeric types.",
        ["import sympy as sp", "from xyzw import symbolic as s"],
    ),
    (
        "Multiplying two 3x3 matrices",
        "Entry (1, 1) is a₁₁b₁₁ + a₁₂b₂₁ + a₁₃b₃₁, as on the slide.",
        ["A, B = s.matrix3('a'), s.matrix3('b')", "AB = A @ B", "AB[0, 0]", "AB[2, 1]"],
    ),
    ("A 3x3 matrix times a vector", "", ["A @ s.vector('xyz')"]),
    (
        "Applying a 4x4 homogeneous matrix",
        "Only w is touched by the zeros of the last row; w = 1 for points, 0 for vectors.",
        ["M = s.matrix4('r')", "p = s.SymVector(sp.symbols('x y z w', real=True))", "M @ p"],
    ),
    (
        "Multiplying two 4x4 homogeneous matrices",
        "The last row stays 0 0 0 1.",
        [
            "S = s.SymMatrix([*sp.symbols('s11 s12 s13 u_x s21 s22 s23 u_y s31 s32 s33 u_z', real=True), 0, 0, 0, 1], 4)",
            "RS = s.matrix4('r') @ S",
            "RS[0, 3]",
            "[RS[3, j] for j in range(4)]",
        ],
    ),
    (
        "Rotate then translate, translate then rotate",
        "`T @ R` rotates first; `R @ T` translates first and so rotates the translation too.",
        [
            "T, R = s.translation('t'), s.linear4(s.matrix3('r'))",
            "[(T @ R)[i, 3] for i in range(3)]",
            "[(R @ s.translation('u'))[i, 3] for i in range(3)]",
        ],
    ),
    (
        "Rule 1: the inverse of a rotation is its transpose",
        "",
        [
            "Rx = s.rotation_x('theta')",
            "Rx.inverse().simplify() == s.rotation_x(-sp.Symbol('theta', real=True)).simplify() == Rx.T",
            "Rx.T",
        ],
    ),
    ("Rule 2 and rule 3: translations and scales", "", ["s.translation('t').inverse_affine()", "s.scaling('s').inverse_affine()"]),
    (
        "Rule 4: (AB)⁻¹ = B⁻¹A⁻¹",
        "Checked on general 3x3 matrices through the cofactor inverse.",
        [
            "A, B = s.matrix3('a'), s.matrix3('b')",
            "lhs = (A @ B).inverse()",
            "rhs = B.inverse() @ A.inverse()",
            "all(sp.simplify(lhs.c[k] - rhs.c[k]) == 0 for k in (0, 4, 8))",
        ],
    ),
    (
        "Inverting a combined rotation and translation",
        "(T S)⁻¹ = S⁻¹ T⁻¹ = Sᵀ T(−t): the last column is −Sᵀt.",
        [
            "TS = s.translation('t') @ s.linear4(s.matrix3('s'))",
            "inv = s.linear4(s.matrix3('s').T) @ s.translation('t').inverse_affine()",
            "[inv[i, 3] for i in range(3)]",
        ],
    ),
    (
        "The inverse by minors, cofactors, adjugate and determinant",
        "",
        ["A = s.matrix3('a')", "A.minors()[0, 0]", "A.cofactors()[0, 1]", "A.det()"],
    ),
    (
        "The generalised camera",
        "M = [u; v; n | −u·q, −v·q, −n·q] maps the VRP q to the origin.",
        ["C = s.camera('u', 'v', 'n', 'q')", "[C[i, 3] for i in range(3)]"],
    ),
    (
        "A quaternion from axis and angle",
        "[cos(θ/2), sin(θ/2) n̂], and its magnitude is 1 for a unit axis.",
        [
            "q = s.quaternion_from_axis_angle('n', 'theta')",
            "q",
            "nx, ny, nz = sp.symbols('n_x n_y n_z', real=True)",
            "sp.simplify(q.norm().subs(nz, sp.sqrt(1 - nx**2 - ny**2)))",
        ],
    ),
    (
        "The Hamilton product",
        "[w₁w₂ − v₁·v₂, w₁v₂ + w₂v₁ + v₁ × v₂]: the scalar part and the first vector component.",
        ["a, b = s.quaternion('a'), s.quaternion('b')", "(a * b).w", "(a * b).c[1]"],
    ),
    (
        "Rotating a point: q p q⁻¹ is the rotation matrix applied to p",
        "",
        [
            "q = s.quaternion('q')",
            "p = s.vector('p')",
            "rotated = q.sandwich(p)",
            "unit = {q.c[0]: sp.sqrt(1 - q.c[1]**2 - q.c[2]**2 - q.c[3]**2)}",
            "all(sp.simplify((rotated[i] - (q.to_matrix() @ p)[i]).subs(unit)) == 0 for i in range(3))",
        ],
    ),
    (
        "The course's spelling: p' = q p q⁻¹ with p = [0, v] a pure quaternion",
        "The same product on numbers, with the course's own pure quaternion: a quarter turn about z takes "
        "[0, (1, 0, 0)] to [0, (0, 1, 0)], and the scalar part stays 0 exactly.",
        [
            "import numpy as np, xyzw as xw",
            "q = xw.Quaternion.from_scalar_vector(np.cos(np.pi / 4), [0.0, 0.0, np.sin(np.pi / 4)])",
            "p = xw.Quaternion.pure([1.0, 0.0, 0.0])",
            "(q * p * q.inverse()).wxyz.round(12) + 0.0",
            "q.sandwich(p).wxyz.round(12) + 0.0",
            "float(q.sandwich(p).w)",
        ],
    ),
    (
        "The right Jacobian of SO(3), from its kernel",
        "Jr(ω) = I − a[ω]× + b[ω]×² (docs/lie.md) for a turn θ about z: the kernel's closed form (it takes "
        "its Taylor series below θ = 0.1, the first branch of each entry) is the familiar "
        "[[sin θ/θ, (1 − cos θ)/θ], [−(1 − cos θ)/θ, sin θ/θ]].",
        [
            "from xyzw.kernels import lie",
            "theta = sp.symbols('theta', positive=True)",
            "closed = lambda e: sp.nsimplify(sp.simplify(e).args[-1][0]) if isinstance(sp.simplify(e), sp.Piecewise) else sp.nsimplify(e)",
            "sp.Matrix(3, 3, [closed(e) for e in lie.so3_right_jacobian((0, 0, theta))])",
        ],
    ),
]


def render() -> str:
    out = [
        "# A primer: the course, derived by the library",
        "",
        "Each formula below is printed by running code (`tools/make_primer.py` writes",
        "this page; the test suite runs it as a doctest). The course's slides hold a",
        "few slips; where they disagree with the mathematics, the mathematics is",
        "printed and the difference is said in [conventions.md](conventions.md)",
        "(the quaternion inverse divides by ‖q‖², slerp is (q₁q₀⁻¹)ᵗq₀).",
        "",
    ]
    env: dict[str, object] = {}
    for title, text, lines in SECTIONS:
        out += [f"## {title}", ""]
        if text:
            out += [text, ""]
        out.append("```python")
        for line in lines:
            out.append(f">>> {line}")
            buf = io.StringIO()
            with contextlib.redirect_stdout(buf):
                try:
                    value = eval(compile(line, "<primer>", "eval"), env)
                except SyntaxError:
                    exec(compile(line, "<primer>", "exec"), env)
                    value = None
            if value is not None:
                out += repr(value).splitlines()
        out += ["", "```", ""]
    return "\n".join(out)


if __name__ == "__main__":
    Path(__file__).resolve().parents[1].joinpath("docs", "primer.md").write_text(render())
