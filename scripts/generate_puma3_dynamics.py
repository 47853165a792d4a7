#!/usr/bin/env python3
"""Generates src/rct/robot/puma3_closed_form.cpp: D(q) and h(q, qd) = C(q, qd) qd + G(q) of a
three-joint arm with the PUMA 560's joint twists in closed form.

Run it from the repository root with Debian's python3-sympy:

    /usr/bin/python3 scripts/generate_puma3_dynamics.py > src/rct/robot/puma3_closed_form.cpp

The build never runs it; its output is committed. The tests check the output against the generic
recursive Newton-Euler model to 1e-12 (tests/robot/puma3_closed_form_test.cpp).

Derivation (Lagrange, everything symbolic except the twists alpha = +pi/2, 0, -pi/2):
  - standard DH, A_i = Rz(theta_i) Tz(d_i) Tx(a_i) Rx(alpha_i), theta_i = q_i + offset_i, with
    a_i, d_i free symbols;
  - link i's inertial parameters in its own frame: mass m, first moment m c = (mx, my, mz),
    inertia about the frame's origin J (6 entries); the dynamics are linear in them;
  - T_i = 1/2 m |v|^2 + v . (w x m c) + 1/2 w' J w with v, w the origin's velocity and the angular
    velocity in frame i; V_i = g (m o_z + (R m c)_z) for gravity g along -z0;
  - D = d2T/dqd2, h_i = sum_k dD_ij/dq_k qd_j qd_k - dT/dq_i + dV/dq_i.
Joint 1 turns about z0, the gravity axis, so T and V do not depend on q1: the derivation sets
theta_1 = 0. Every entry is reduced modulo s^2 + c^2 = 1 and written as a sum of trigonometric
monomials in (s2, c2, s3, c3), and of qd_j qd_k for h, each times a coefficient that depends
only on the parameters. Those coefficients are computed once per arm (puma3_coefficients); per
state the cost is the monomials and one multiply-add per term.
"""

import re
import sys

import sympy as sp

s = sp.symbols("s1:4")
c = sp.symbols("c1:4")
qd = sp.symbols("qd1:4")
g = sp.Symbol("g")
a = sp.symbols("a1:4")
d = sp.symbols("d1:4")
m = sp.symbols("m1:4")
mc = [sp.symbols(f"mx{i} my{i} mz{i}") for i in range(1, 4)]
J = [sp.symbols(f"Jxx{i} Jxy{i} Jxz{i} Jyy{i} Jyz{i} Jzz{i}") for i in range(1, 4)]
TWIST_SIN = (1, 0, -1)  # sin(alpha_i); cos(alpha_i) = 0, 1, 0
TWIST_COS = (0, 1, 0)


def dh(i):
    ct, st, ca, sa = c[i], s[i], TWIST_COS[i], TWIST_SIN[i]
    rot = sp.Matrix([[ct, -st * ca, st * sa], [st, ct * ca, -ct * sa], [0, sa, ca]])
    return rot, sp.Matrix([a[i] * ct, a[i] * st, d[i]])


def inertia(i):
    xx, xy, xz, yy, yz, zz = J[i]
    return sp.Matrix([[xx, xy, xz], [xy, yy, yz], [xz, yz, zz]])


def d_dtheta(expr, i):
    """d/dtheta_i of a polynomial in s_i, c_i."""
    return sp.diff(expr, s[i]) * c[i] - sp.diff(expr, c[i]) * s[i]


def derive():
    rot = sp.eye(3)
    origin = sp.zeros(3, 1)
    axes, origins, rots = [], [], []
    for i in range(3):
        axes.append(rot[:, 2])
        r, p = dh(i)
        origin = origin + rot * p
        rot = rot * r
        origins.append(origin)
        rots.append(rot)
    kinetic = 0
    potential = 0
    qdv = sp.Matrix(qd)
    for i in range(3):
        w = sp.zeros(3, 1)
        v = sp.zeros(3, 1)
        for j in range(i + 1):
            w += axes[j] * qd[j]
            v += axes[j].cross(origins[i] - (origins[j - 1] if j > 0 else sp.zeros(3, 1))) * qd[j]
        wb = rots[i].T * w
        vb = rots[i].T * v
        first = sp.Matrix(mc[i])
        kinetic += (
            sp.Rational(1, 2) * m[i] * vb.dot(vb)
            + vb.dot(wb.cross(first))
            + sp.Rational(1, 2) * (wb.T * inertia(i) * wb)[0]
        )
        potential += g * (m[i] * origins[i][2] + (rots[i] * first)[2])
    at_zero = {s[0]: 0, c[0]: 1}
    kinetic = sp.expand(kinetic.subs(at_zero))
    potential = sp.expand(potential.subs(at_zero))
    dmat = sp.Matrix(3, 3, lambda i, j: sp.diff(kinetic, qd[i], qd[j]))
    bias = []
    for i in range(3):
        hi = 0
        for j in range(3):
            for k in (1, 2):
                hi += d_dtheta(dmat[i, j], k) * qd[j] * qd[k]
        if i > 0:
            hi += -d_dtheta(kinetic, i) + d_dtheta(potential, i)
        bias.append(sp.expand(hi))
    return dmat, bias


TRIG = (s[1], c[1], s[2], c[2])


def reduce_trig(expr):
    """Canonical form: s2, s3 to at most the first power (s^2 = 1 - c^2)."""
    _, rem = sp.reduced(
        sp.expand(expr), [s[1] ** 2 + c[1] ** 2 - 1, s[2] ** 2 + c[2] ** 2 - 1], s[1], s[2], c[1], c[2], qd[0], qd[1], qd[2], g, order="lex"
    )
    return sp.expand(rem)


def cxx(expr):
    """C++ text of an expression, small integer powers as products."""
    text = sp.ccode(expr)
    return re.sub(r"pow\((\w+), (\d)\)", lambda mt: "(" + "*".join([mt.group(1)] * int(mt.group(2))) + ")", text)


def terms(expr, gens):
    poly = sp.Poly(expr, *gens)
    return [(mon, sp.factor_terms(sp.expand(coef))) for mon, coef in poly.terms()]


def main():
    dmat, bias = derive()
    gens = TRIG + (qd[0], qd[1], qd[2], g)
    names = ("s2", "c2", "s3", "c3", "qd[0]", "qd[1]", "qd[2]", "g")
    coefficients = []  # distinct parameter expressions, by index
    index = {}

    def slot(coef):
        for sign in (1, -1):
            key = sp.srepr(sp.expand(sign * coef))
            if key in index:
                return index[key], sign
        index[sp.srepr(sp.expand(coef))] = len(coefficients)
        coefficients.append(coef)
        return len(coefficients) - 1, 1

    def entry_code(expr):
        out = []
        for mon, coef in terms(reduce_trig(expr), gens):
            # gravity's magnitude g is a parameter: fold it into the coefficient
            k, sign = slot(sp.expand(coef * g) if mon[7] else coef)
            out.append((sign, k, tuple(mon[:7])))
        return out

    dcode = {(i, j): entry_code(dmat[i, j]) for i in range(3) for j in range(i + 1)}
    hcode = [entry_code(bias[i]) for i in range(3)]

    # The parameters, unpacked from Puma3Parameters where a coefficient uses them.
    params = list(m) + [x for t in mc for x in t] + [x for t in J for x in t] + list(a) + list(d) + [g]
    w = sys.stdout.write
    w("// GENERATED by scripts/generate_puma3_dynamics.py from the Lagrangian of a three-joint arm\n")
    w("// with the PUMA 560's joint twists; do not edit. Checked against the recursive Newton-Euler\n")
    w("// model in tests/robot/puma3_closed_form_test.cpp.\n")
    w('#include "rct/robot/puma3_closed_form.hpp"\n\nnamespace rct {\n\n')
    w("// clang-format off\n")
    w(f"static_assert(kPuma3Coefficients == {len(coefficients)}, \"regenerate the header's count\");\n\n")
    w("void puma3_coefficients(const Puma3Parameters& p, Puma3Coefficients& k) {\n")
    unpack = {}
    for i in range(3):
        unpack[m[i]] = f"p.mass[{i}]"
        for j in range(3):
            unpack[mc[i][j]] = f"p.first_moment[{i}][{j}]"
        for j in range(6):
            unpack[J[i][j]] = f"p.inertia[{i}][{j}]"
        unpack[a[i]] = f"p.a[{i}]"
        unpack[d[i]] = f"p.d[{i}]"
    unpack[g] = "p.gravity"
    for sym in params:
        if any(sym in coef.free_symbols for coef in coefficients):
            w(f"  const double {sym} = {unpack[sym]};\n")
    repl, reduced = sp.cse(coefficients, symbols=sp.numbered_symbols("t"))
    for sym, expr in repl:
        w(f"  const double {sym} = {cxx(expr)};\n")
    for i, expr in enumerate(reduced):
        w(f"  k.c[{i}] = {cxx(expr)};\n")
    w("}\n\n")

    # Per state: the trigonometric monomials and the products qd_j qd_k once each, then every entry
    # as sum over velocity products of (sum of coefficient x trigonometric monomial).
    trig_names = names[:4]
    vel_names = names[4:7]

    def trig_symbol(mon):
        return sp.Symbol("m_" + "".join(f"{n}{p}" for n, p in zip(trig_names, mon[:4]) if p) if any(mon[:4]) else "1")

    def vel_text(vel):
        return "*".join(name for power, name in zip(vel, vel_names) for _ in range(power))

    all_terms = [t for code in list(dcode.values()) + hcode for t in code]
    trig_monomials = sorted({mon[:4] for _, _, mon in all_terms if any(mon[:4])})
    products = [sp.Mul(*[sym ** p for sym, p in zip((sp.Symbol("s2"), sp.Symbol("c2"), sp.Symbol("s3"), sp.Symbol("c3")), mon)]) for mon in trig_monomials]
    trig_repl, trig_exprs = sp.cse(products, symbols=sp.numbered_symbols("u"))

    def group_text(code):
        groups = {}
        for sign, kk, mon in code:
            groups.setdefault(mon[4:7], []).append((sign, kk, mon))
        pieces = []
        for vel in sorted(groups, reverse=True):
            sums = []
            for sign, kk, mon in groups[vel]:
                term = f"k.c[{kk}]" if not any(mon[:4]) else f"k.c[{kk}] * {trig_symbol(mon)}"
                sums.append(("+ " if sign > 0 else "- ") + term)
            body = " ".join(sums)
            body = body[2:] if body.startswith("+ ") else "-" + body[2:]
            if any(vel):
                pieces.append(f"({body}) * {vel_text(vel)}")
            else:
                pieces.append(f"({body})" if len(sums) > 1 else body)
        return " + ".join(pieces) if pieces else "0.0"

    def trig_prelude():
        out = "  const double s2 = t.s2, c2 = t.c2, s3 = t.s3, c3 = t.c3;\n"
        for sym, expr in trig_repl:
            out += f"  const double {sym} = {cxx(expr)};\n"
        for mon, expr in zip(trig_monomials, trig_exprs):
            out += f"  const double {trig_symbol(mon + (0, 0, 0))} = {cxx(expr)};\n"
        return out

    w("void puma3_mass_and_bias(const Puma3Coefficients& k, const Puma3Trig& t, const double* qd,\n")
    w("                         double* d, double* h) {\n")
    w(trig_prelude())
    for i in range(3):
        for j in range(i + 1):
            w(f"  d[{i + 3 * j}] = {group_text(dcode[(i, j)])};\n")
            if i != j:
                w(f"  d[{j + 3 * i}] = d[{i + 3 * j}];\n")
    for i in range(3):
        w(f"  h[{i}] = {group_text(hcode[i])};\n")
    w("}\n// clang-format on\n\n}  // namespace rct\n")
    sys.stderr.write(
        f"{len(coefficients)} coefficients; terms: D {sum(len(v) for v in dcode.values())}, h {sum(len(v) for v in hcode)}\n"
    )


if __name__ == "__main__":
    main()
