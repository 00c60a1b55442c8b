#!/usr/bin/env python3
"""Generate the full-body occupant models models/occupant_m50.urdf and models/occupant_f50.urdf
and the default postures models/postures/*.yaml from the copied source data.

Inputs (all inside the project; data/README.md gives their provenance):
  data/segment_inertia/deleva1996_table4.csv       segment masses, COMs, radii of gyration, lengths
  data/lumbar_christophy2012_skeleton/bodies.csv   L4/L5 joint centre, lumbar levels, torso frame
  data/passenger_millard2024/bodies.csv            torso-to-cerv7 offset (where T1 sits on the trunk)
  data/fullbody_rajagopal2016/bodies.csv           hip, lumbar, shoulder and heel placement
  data/fullbody_rajagopal2016/coordinates.csv      shoulder and elbow ranges of motion
  models/neck_m50.urdf                             the head-neck chain (via tools/gen_neck_urdf.py,
                                                   whose functions rebuild it from its own data)

The model (docs/models.md, section 2): pelvis (de Leva's lower trunk, LPT) -> L4-L5 ball joint
(Christophy L4/L5 centre) -> trunk (UPT + MPT) -> fixed T1 -> the unchanged neck chain C7..C1 and
head with its 72 muscles; shoulders (ball rotations on a translational shoulder-girdle bushing), elbows (hinge, forearm with hand), hips (ball), knees
and ankles (hinges). Passive laws: Anderson & Pandy 1999 exponential limit moments (hip, knee,
ankle, lumbar) as occ:curve, analogues for shoulder and elbow (assumption), damping 0.1 N m s/rad.
Contact surfaces on buttocks, thighs, shanks, back, shoulders, head and feet. Named points.

Usage:
  python3 tools/gen_occupant_urdf.py            regenerate the two models and the postures, print a report
  python3 tools/gen_occupant_urdf.py --check    regenerate in memory; exit 0 if every file is identical,
                                                1 (with a diff) if one differs or is missing
  python3 tools/gen_occupant_urdf.py --tables   print the markdown tables used in docs/models.md

Every run validates the generated text before anything is written or compared (VALIDATION FAILED,
exit status 2): XML and tree, total mass = reference body mass within 1e-9 kg, every inertia
positive definite with the triangle inequality on its principal moments, the embedded neck equal to
models/neck_m50.urdf element by element (female: masses and inertias scaled by the documented
factor), passive curves monotone and within 1 % of the exponential law, postures inside the hard
limits; then, when build/occusim exists, `occusim check` on each written (or temporary) model file.

Python 3 standard library only; deterministic output (fixed order, %.15g numbers, no time stamps).
"""
import argparse
import csv
import difflib
import hashlib
import io
import math
import os
import subprocess
import sys
import tempfile
import xml.etree.ElementTree as ET

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.normpath(os.path.join(HERE, ".."))
sys.path.insert(0, HERE)
import gen_neck_urdf as neck  # noqa: E402  (the head-neck generator: its model and text)

DATA = os.path.join(ROOT, "data")
MODELS = os.path.join(ROOT, "models")
NECK_URDF = os.path.join(MODELS, "neck_m50.urdf")
POSTURE_DIR = os.path.join(MODELS, "postures")
OCC_BINARY = os.path.join(ROOT, "build", "occusim")
OCC_NS = "https://occusim.org/ns/1"

DELEVA = os.path.join("segment_inertia", "deleva1996_table4.csv")
CHRISTOPHY = os.path.join("lumbar_christophy2012_skeleton", "bodies.csv")
PASSENGER = os.path.join("passenger_millard2024", "bodies.csv")
RAJ_BODIES = os.path.join("fullbody_rajagopal2016", "bodies.csv")
RAJ_COORDS = os.path.join("fullbody_rajagopal2016", "coordinates.csv")
INPUTS = [(DELEVA, "segment masses, COMs, radii of gyration, lengths (de Leva 1996 Table 4)"),
          (CHRISTOPHY, "L4/L5 joint centre and lumbar levels (Christophy 2012)"),
          (PASSENGER, "torso-to-cerv7 offset (Millard passenger composite)"),
          (RAJ_BODIES, "hip, lumbar, shoulder and heel placement (Rajagopal 2016)"),
          (RAJ_COORDS, "shoulder and elbow ranges (Rajagopal 2016)")]

# name, sex, body mass [kg], stature [m]: de Leva 1996's reference subjects
SUBJECTS = [("m50", "male", 73.0, 1.741), ("f50", "female", 61.9, 1.735)]
MALE_STATURE = 1.741

# ---- documented assumptions (docs/models.md 2.4); literature values are marked ----------------
ANKLE_HEIGHT_H = 0.039      # ankle joint centre above the floor / stature (Winter 2009 Fig. 4.1,
                            # after Drillis & Contini 1966)
HIP_BREADTH_H = 0.191       # hip breadth / stature (same figure)
SHOULDER_BREADTH_H = 0.259  # shoulder breadth / stature (same figure)
FOOT_BREADTH_H = 0.055      # foot breadth / stature (same figure)
DENSITY = {"thigh": 1050.0, "shank": 1090.0}  # kg/m^3, Dempster 1955 via Winter 2009 Table 4.1
BUTTOCK_RADIUS = 0.080      # m, assumption
BUTTOCK_DEPTH = 0.105       # m below the hip centres: ischial tuberosity ~0.08 m + ~0.025 m tissue
BUTTOCK_BACK = 0.045        # m posterior of the hip centres (ischial tuberosities), assumption
THORAX_SKIN = 0.010         # m of skin over the thoracic spinous processes, assumption
LUMBAR_BACK = 0.075         # m from the lumbar body centres to the back skin, assumption
BACK_RADIUS = 0.050         # m, back capsule radius, assumption
BACK_HALF_WIDTH = 0.150     # m, half the back contact width (0.30 m), assumption
HEAD_RADIUS = 0.100         # m, about half the head length (~0.20 m), assumption
PELVIS_FRONT = (0.055, 0.060, 0.040, 0.100)  # m: anterior, superior of mid-hip, radius, half width
                            # of the capsule over the anterior superior iliac spines (a clamp
                            # plate's contact; assumption, docs/models.md 2.6)
CHEST_DEPTH_H = 0.130       # chest depth / stature at the upper thorax (~0.23 m for the male;
                            # assumption after Winter 2009 Fig. 4.1 proportions): the chest
                            # capsule's front lies this far in front of the back_upper surface
PASSIVE_DAMPING = 0.1       # N m s/rad, Falisse et al. 2019 (PredSim default) for every joint
MOMENT_CAP = 200.0          # N m: the curves end where the exponential law reaches it (assumption)
LIMIT_VELOCITY = 100.0      # rad/s, URDF <limit velocity> (required by URDF, unused by occusim)
CURVE_TOL_REL, CURVE_TOL_ABS = 0.01, 0.02   # interpolated curve vs the law: 1 % + 0.02 N m
COM_TOL_DELEVA = 0.020      # m: standing COM height vs the pure de Leva figure (docs 2.7)

# Anderson & Pandy 1999 passive limit moments, as tabulated by Falisse et al. 2019
# (3dpredictsim PassiveMomentsData.m): Tau(q) = K1 exp(K2 (q - th2)) + K3 exp(K4 (q - th1)),
# theta = [th1, th2], q in the OpenSim coordinate (gait2392 / Rajagopal signs).
ANDERSON = {
    "hip_flexion": ([-2.44, 5.05, 1.51, -21.88], [-0.6981, 1.81]),
    "hip_adduction": ([-0.03, 14.94, 0.03, -14.94], [-0.5, 0.5]),
    "hip_rotation": ([-0.03, 14.94, 0.03, -14.94], [-0.92, 0.92]),
    "knee_angle": ([-6.09, 33.94, 11.03, -11.33], [-2.4, 0.13]),
    "ankle_angle": ([-2.03, 38.11, 0.18, -12.12], [-0.74, 0.52]),
    "lumbar_extension": ([-0.35, 30.72, 0.25, -20.36], [-0.5235987755982988, 0.17]),
    "lumbar_bending": ([-0.25, 20.36, 0.25, -20.36], [-0.3490658503988659, 0.3490658503988659]),
    "lumbar_rotation": ([-0.25, 20.36, 0.25, -20.36], [-0.3490658503988659, 0.3490658503988659]),
}

NECK_LINKS = ["T1", "C7", "C6", "C5", "C4", "C3", "C2", "C1", "head"]
NECK_JOINTS = ["C7-T1", "C6-C7", "C5-C6", "C4-C5", "C3-C4", "C2-C3", "C1-C2", "C0-C1"]
N_DOF = 51   # L4-L5 3 + neck 24 + shoulders 12 + elbows 2 + hips 6 + knees 2 + ankles 2

# Shoulder girdle (assumption, docs/models.md 2.5): the clavicle and scapula are not links, so the
# shoulder joint centre is carried on the thorax by a translational spring-damper, the same along
# the three axes. Stiffness: the order of magnitude of Compigne et al. 2004 (Stapp Car Crash J 48,
# lateral PMHS shoulder impacts, 23.4 kg at 1.5 m/s, about 30 mm peak deflection). Damping: about
# 0.3 of critical for the male upper arm + forearm (3.6 kg) on it.
SHOULDER_GIRDLE_STIFFNESS = 5.0e4   # N/m
SHOULDER_GIRDLE_DAMPING = 250.0     # N s/m


class ValidationError(Exception):
    pass


def fail(msg):
    raise ValidationError(msg)


fmt = neck.fmt


def vec(v):
    return " ".join(fmt(x) for x in v)


def add(a, b):
    return [a[i] + b[i] for i in range(3)]


def sub(a, b):
    return [a[i] - b[i] for i in range(3)]


def scale(v, k):
    return [k * x for x in v]


def norm(a):
    return math.sqrt(sum(x * x for x in a))


def clean(v):
    return [round(x, 12) + 0.0 for x in v]


def sha256(path):
    with open(path, "rb") as fh:
        return hashlib.sha256(fh.read()).hexdigest()


def read_csv(path):
    with open(path, newline="") as fh:
        return list(csv.DictReader(fh))


# ---------------------------------------------------------------------------------------------
# small linear algebra
# ---------------------------------------------------------------------------------------------
def mat_zero():
    return [[0.0] * 3 for _ in range(3)]


def mat_add(A, B):
    return [[A[i][j] + B[i][j] for j in range(3)] for i in range(3)]


def rotate_inertia(R, D):
    """R diag(D) R^T: principal moments D along the columns of R."""
    return [[sum(R[i][k] * D[k] * R[j][k] for k in range(3)) for j in range(3)] for i in range(3)]


def parallel_axis(m, r):
    """m (|r|^2 E - r r^T): the inertia of a point mass m at r about the origin."""
    rr = sum(x * x for x in r)
    return [[m * ((rr if i == j else 0.0) - r[i] * r[j]) for j in range(3)] for i in range(3)]


def eigen_sym(A):
    """Eigenvalues of a symmetric 3x3 matrix (cyclic Jacobi), ascending."""
    a = [row[:] for row in A]
    for _ in range(100):
        off = a[0][1] ** 2 + a[0][2] ** 2 + a[1][2] ** 2
        if off < 1e-30 * max(1e-300, sum(a[i][i] ** 2 for i in range(3))):
            break
        for p, q in ((0, 1), (0, 2), (1, 2)):
            if a[p][q] == 0.0:
                continue
            th = (a[q][q] - a[p][p]) / (2 * a[p][q])
            t = (1.0 if th >= 0 else -1.0) / (abs(th) + math.sqrt(th * th + 1))
            c = 1 / math.sqrt(t * t + 1)
            s = t * c
            for k in range(3):  # columns p, q
                akp, akq = a[k][p], a[k][q]
                a[k][p], a[k][q] = c * akp - s * akq, s * akp + c * akq
            for k in range(3):  # rows p, q
                apk, aqk = a[p][k], a[q][k]
                a[p][k], a[q][k] = c * apk - s * aqk, s * apk + c * aqk
    return sorted(a[i][i] for i in range(3))


def combine(parts):
    """parts: [(mass, com, I about own COM in link axes)] -> (mass, com, I about the common COM)."""
    m = sum(p[0] for p in parts)
    com = [sum(p[0] * p[1][i] for p in parts) / m for i in range(3)]
    I = mat_zero()
    for pm, pc, pI in parts:
        I = mat_add(I, mat_add(pI, parallel_axis(pm, sub(pc, com))))
    return m, com, I


# ---------------------------------------------------------------------------------------------
# passive laws: exponential limit moments sampled into occ:curve points
# ---------------------------------------------------------------------------------------------
def law_from_anderson(name, sign=1):
    """Anderson's law in occusim's coordinate q = sign * q_OpenSim, as Tau(q) = A exp(a (q - hi))
    + B exp(b (q - lo)) with A < 0 < a (upper limit) and B > 0 > b (lower limit)."""
    K, th = ANDERSON[name]
    law = {"A": K[0], "a": K[1], "hi": th[1], "B": K[2], "b": K[3], "lo": th[0],
           "src": "Anderson & Pandy 1999 %s" % name}
    if sign == -1:
        law = flip(law)
        law["src"] += " (sign of q reversed)"
    return law


def flip(law):
    """The law of the coordinate -q: Tau'(q) = -Tau(-q) (mirror for left-side x and y axes)."""
    return {"A": -law["B"], "a": -law["b"], "hi": -law["lo"],
            "B": -law["A"], "b": -law["a"], "lo": -law["hi"], "src": law["src"]}


def law_tau(law, q):
    return law["A"] * math.exp(law["a"] * (q - law["hi"])) + law["B"] * math.exp(law["b"] * (q - law["lo"]))


def law_moment(law, q):
    """occusim's M(q): Q = -M, so M = -Tau (non-decreasing)."""
    return -law_tau(law, q)


def law_slope(law, q):
    return -(law["A"] * law["a"] * math.exp(law["a"] * (q - law["hi"]))
             + law["B"] * law["b"] * math.exp(law["b"] * (q - law["lo"])))


def check_law(law, what):
    if not (law["A"] < 0 < law["a"] and law["B"] > 0 > law["b"] and law["lo"] < law["hi"]):
        fail("%s: passive law coefficients do not give a restoring moment (%r)" % (what, law))


def solve_moment(law, target, lo, hi):
    """q in [lo, hi] with M(q) = target (M increasing), by bisection."""
    for _ in range(200):
        mid = 0.5 * (lo + hi)
        if law_moment(law, mid) < target:
            lo = mid
        else:
            hi = mid
    return 0.5 * (lo + hi)


def curve_points(law, what):
    """Deflection-moment points from M = -MOMENT_CAP to +MOMENT_CAP, spaced so that the monotone
    cubic of occusim (Fritsch-Carlson) stays within 1 % + 0.02 N m of the law."""
    check_law(law, what)
    d_lo = solve_moment(law, -MOMENT_CAP, law["lo"] - 10.0, law["hi"])
    d_hi = solve_moment(law, MOMENT_CAP, law["lo"], law["hi"] + 10.0)
    def kappa(d):
        return abs(law_slope(law, d)) / (abs(law_moment(law, d)) + 1.0)

    xs, h_prev = [d_lo], 0.002
    while xs[-1] < d_hi:
        d = xs[-1]
        h = min(0.15, 1.5 * h_prev)          # spacing grows by at most 1.5 from point to point
        for _ in range(3):                   # and resolves the steeper end of the interval
            k = max(kappa(d), kappa(min(d + h, d_hi)))
            h = min(h, max(0.002, 0.3 / max(k, 1e-9)))
        h_prev = h
        xs.append(min(d + h, d_hi))
        if d_hi - xs[-1] < 0.25 * h and xs[-1] != d_hi:
            xs[-1] = d_hi
    pts = [(float("%.12g" % x), float("%.12g" % law_moment(law, x))) for x in xs]
    for k in range(1, len(pts)):
        if not (pts[k][0] > pts[k - 1][0]) or pts[k][1] < pts[k - 1][1]:
            fail("%s: curve points not increasing at point %d" % (what, k))
    worst = curve_error(law, pts)
    if worst > 1.0:
        fail("%s: interpolated curve misses the law by %.3g of the tolerance" % (what, worst))
    return pts, worst


def pchip_slopes(x, y):
    """The tangents of src/model/compile.c pchip_slopes (two-sided curve)."""
    n = len(x)
    h = [x[k + 1] - x[k] for k in range(n - 1)]
    dl = [(y[k + 1] - y[k]) / h[k] for k in range(n - 1)]
    m = [0.0] * n
    for k in range(1, n - 1):
        if dl[k - 1] * dl[k] <= 0:
            m[k] = 0.0
        else:
            w1, w2 = 2 * h[k] + h[k - 1], h[k] + 2 * h[k - 1]
            m[k] = (w1 + w2) / (w1 / dl[k - 1] + w2 / dl[k])
    for e in range(2):
        i0, i1 = (0, 1) if e == 0 else (n - 2, n - 3)
        d0, d1, h0, h1 = dl[i0], dl[i1], h[i0], h[i1]
        t = ((2 * h0 + h1) * d0 - h0 * d1) / (h0 + h1)
        if t * d0 <= 0:
            t = 0.0
        elif d0 * d1 <= 0 and abs(t) > abs(3 * d0):
            t = 3 * d0
        m[0 if e == 0 else n - 1] = t
    return m


def curve_error(law, pts):
    """Largest |interpolated - law| / (rel |law| + abs) over a fine grid inside the points."""
    x = [p[0] for p in pts]
    y = [p[1] for p in pts]
    m = pchip_slopes(x, y)
    worst = 0.0
    for i in range(len(x) - 1):
        hh = x[i + 1] - x[i]
        for j in range(1, 8):
            s = j / 8.0
            h00, h10 = (1 + 2 * s) * (1 - s) ** 2, s * (1 - s) ** 2
            h01, h11 = s * s * (3 - 2 * s), s * s * (s - 1)
            v = h00 * y[i] + h10 * hh * m[i] + h01 * y[i + 1] + h11 * hh * m[i + 1]
            ex = law_moment(law, x[i] + s * hh)
            worst = max(worst, abs(v - ex) / (CURVE_TOL_REL * abs(ex) + CURVE_TOL_ABS))
    return worst


# ---------------------------------------------------------------------------------------------
# source data
# ---------------------------------------------------------------------------------------------
def num(row, key, what):
    try:
        v = float(row[key])
    except (KeyError, ValueError):
        fail("%s: column %s missing or not a number" % (what, key))
    if not math.isfinite(v):
        fail("%s: column %s not finite" % (what, key))
    return v


def xyz(row, pattern, what):
    return [num(row, pattern % a, what) for a in "xyz"]


def read_deleva(data_dir):
    """{(segment, origin code, other code, sex): row with numbers}."""
    table = {}
    for r in read_csv(os.path.join(data_dir, DELEVA)):
        key = (r["segment"], r["origin_endpoint"].split()[0], r["other_endpoint"].split()[0], r["sex"])
        if key in table:
            fail("de Leva table: duplicate row %r" % (key,))
        what = "de Leva %s %s" % (r["segment"], r["sex"])
        table[key] = {"L": num(r, "reference_length_mm", what) / 1000.0,
                      "mass": num(r, "mass_pct_of_body_mass", what) / 100.0,
                      "com": num(r, "com_pct_of_length_from_origin", what) / 100.0,
                      "r_sag": num(r, "r_gyration_sagittal_pct_of_length", what) / 100.0,
                      "r_trans": num(r, "r_gyration_transverse_pct_of_length", what) / 100.0,
                      "r_long": num(r, "r_gyration_longitudinal_pct_of_length", what) / 100.0,
                      "row": "%s %s-%s" % (r["segment"], key[1], key[2])}
    return table


# The de Leva rows used, by role (segment, origin code, other code)
DL_ROWS = {
    "head": ("Head", "VERT", "MIDG"),          # mass only (the model's head is the neck model's)
    "head_alt": ("Head (alt.)", "VERT", "CERV"),  # pure de Leva COM figure (report, test)
    "trunk": ("Trunk", "SUPR", "MIDH"),
    "upt": ("Upper part of trunk (UPT)", "SUPR", "XYPH"),
    "mpt": ("Middle part of trunk (MPT)", "XYPH", "OMPH"),
    "lpt": ("Lower part of trunk (LPT)", "OMPH", "MIDH"),
    "trunk_msho": ("Trunk (alt.)", "MSHO", "MIDH"),
    "trunk_cerv": ("Trunk (alt.)", "CERV", "MIDH"),
    "upper_arm": ("Upper arm", "SJC", "EJC"),
    "forearm": ("Forearm", "EJC", "WJC"),
    "hand": ("Hand", "WJC", "MET3"),
    "thigh": ("Thigh", "HJC", "KJC"),
    "shank": ("Shank (alt.)", "KJC", "AJC"),
    "foot": ("Foot", "HEEL", "TTIP"),
}
# every segment of de Leva's whole body once (the mass percentages that should sum to 100)
DL_WHOLE_BODY = [("head", 1), ("upt", 1), ("mpt", 1), ("lpt", 1), ("upper_arm", 2), ("forearm", 2),
                 ("hand", 2), ("thigh", 2), ("shank", 2), ("foot", 2)]


def deleva_rows(table, sex):
    out = {}
    for role, (seg, o, e) in DL_ROWS.items():
        key = (seg, o, e, sex)
        if key not in table:
            fail("de Leva table has no row %r" % (key,))
        out[role] = table[key]
    t = out["trunk"]
    parts = out["upt"]["L"] + out["mpt"]["L"] + out["lpt"]["L"]
    if abs(parts - t["L"]) > 1e-9:
        fail("de Leva %s: UPT + MPT + LPT lengths %.4f m differ from the trunk %.4f m" % (sex, parts, t["L"]))
    if abs(out["upt"]["mass"] + out["mpt"]["mass"] + out["lpt"]["mass"] - t["mass"]) > 1e-9:
        fail("de Leva %s: UPT + MPT + LPT masses differ from the trunk mass" % sex)
    if abs(out["head_alt"]["mass"] - out["head"]["mass"]) > 1e-12:
        fail("de Leva %s: the two head definitions have different masses" % sex)
    return out


def source_geometry(data_dir):
    """Offsets from the OpenSim models, each cross-checked (male size; the female scales them)."""
    ch = {r["body"]: r for r in read_csv(os.path.join(data_dir, CHRISTOPHY))}
    ps = {r["body"]: r for r in read_csv(os.path.join(data_dir, PASSENGER))}
    rj = {r["body"]: r for r in read_csv(os.path.join(data_dir, RAJ_BODIES))}
    rc = {r["coordinate"]: r for r in read_csv(os.path.join(data_dir, RAJ_COORDS))}

    def jc(b):
        return xyz(ch[b], "DERIVED_joint_center_ground_%s_m", b)

    pelvis_c = xyz(ch["pelvis"], "DERIVED_body_origin_ground_%s_m", "pelvis")
    torso_c = xyz(ch["torso"], "DERIVED_body_origin_ground_%s_m", "torso")
    for b in ("lumbar5", "lumbar4", "lumbar3", "lumbar2", "lumbar1"):
        if any(x != 0.0 for x in xyz(ch[b], "joint_ori_in_parent_%s_rad", b)):
            fail("Christophy %s: joint frame rotated" % b)
    # Christophy coordinates default to 0, so the DERIVED ground positions are the zero pose;
    # chain the published offsets L4/L5 -> torso origin to confirm it.
    chain = [0.0, 0.0, 0.0]
    for b in ("lumbar4", "lumbar3", "lumbar2", "lumbar1"):
        chain = sub(chain, xyz(ch[b], "joint_loc_in_child_%s_m", b))
        nxt = {"lumbar4": "lumbar3", "lumbar3": "lumbar2", "lumbar2": "lumbar1", "lumbar1": "torso"}[b]
        chain = add(chain, xyz(ch[nxt], "joint_loc_in_parent_%s_m", nxt))
    l45 = jc("lumbar4")
    torso_off = sub(torso_c, l45)
    if norm(sub(chain, torso_off)) > 1e-9:
        fail("Christophy: chained offsets L4/L5 -> torso %r disagree with DERIVED %r" % (chain, torso_off))
    # The passenger composite welds the same torso to Christophy's L1 (same frame)
    if xyz(ps["torso"], "joint_loc_in_parent_%s_m", "torso") != xyz(ch["torso"], "joint_loc_in_parent_%s_m", "torso"):
        fail("passenger torso weld differs from Christophy's: not the same torso frame")
    if ps["cerv7"]["parent_body"] != "torso" or any(x != 0.0 for x in xyz(ps["cerv7"], "joint_ori_in_parent_%s_rad", "cerv7")):
        fail("passenger cerv7 is not on the torso with a parallel frame")
    torso_cerv7 = xyz(ps["cerv7"], "joint_loc_in_parent_%s_m", "cerv7")
    neck_pass_scale = (num(ps["cerv7"], "joint_loc_in_child_x_m", "cerv7") /
                       0.00684)  # Mortensen cerv7 joint_loc_in_child_x (report only)

    hip = xyz(rj["femur_r"], "joint_loc_in_parent_%s_m", "femur_r")
    back = xyz(rj["torso"], "joint_loc_in_parent_%s_m", "torso")
    acromial = xyz(rj["humerus_r"], "joint_loc_in_parent_%s_m", "humerus_r")
    if rj["femur_r"]["parent_body"] != "pelvis" or rj["torso"]["parent_body"] != "pelvis" or \
            rj["humerus_r"]["parent_body"] != "torso" or rj["calcn_r"]["parent_body"] != "talus_r":
        fail("Rajagopal: unexpected parents for femur_r, torso, humerus_r or calcn_r")
    hip_l = xyz(rj["femur_l"], "joint_loc_in_parent_%s_m", "femur_l")
    if hip_l != [hip[0], hip[1], -hip[2]]:
        fail("Rajagopal hips are not mirror images")
    heel = xyz(rj["calcn_r"], "joint_loc_in_parent_%s_m", "calcn_r")
    if xyz(rj["talus_r"], "joint_loc_in_child_%s_m", "talus_r") != [0.0, 0.0, 0.0]:
        fail("Rajagopal talus origin is not at the ankle joint")

    def rng(c):
        return (num(rc[c], "range_min", c), num(rc[c], "range_max", c))

    ranges = {c: rng(c) for c in ("arm_flex_r", "arm_add_r", "arm_rot_r", "elbow_flex_r")}
    lumbar_ranges = {}
    for r in read_csv(os.path.join(data_dir, "lumbar_christophy2012_skeleton", "coordinates.csv")):
        if r["status"] == "independent":
            lumbar_ranges[r["coordinate"]] = (num(r, "range_min", r["coordinate"]), num(r, "range_max", r["coordinate"]))
    # L4/L5 relative to the mid-hip point: Christophy pelvis frame = Rajagopal pelvis frame (assumption)
    l45_pelvis = sub(l45, pelvis_c)
    l45_midh = [l45_pelvis[0] - hip[0], l45_pelvis[1] - hip[1], 0.0]
    levels = {k: sub(jc(b), l45) for k, b in (("L3L4", "lumbar3"), ("L2L3", "lumbar2"), ("L1L2", "lumbar1"))}
    return {"l45_midh": clean(l45_midh), "l45_pelvis": l45_pelvis, "torso_off": clean(torso_off),
            "torso_cerv7": torso_cerv7, "hip": hip, "back": back, "acromial": acromial,
            "heel": heel, "ranges": ranges, "lumbar_ranges": lumbar_ranges, "levels": levels,
            "neck_pass_scale": neck_pass_scale, "back_midh": [back[0] - hip[0], back[1] - hip[1], 0.0]}


def neck_source(data_dir):
    """The neck model rebuilt by its generator, checked equal to models/neck_m50.urdf."""
    model = neck.build_model(data_dir, neck.DEFAULT_STIFFENING)
    text = neck.urdf_text(model, data_dir)
    neck.validate(text, model)
    try:
        with open(NECK_URDF, encoding="utf-8", newline="") as fh:
            on_disk = fh.read()
    except OSError as e:
        fail("cannot read %s: %s" % (NECK_URDF, e.strerror))
    if on_disk != text:
        fail("models/neck_m50.urdf differs from what tools/gen_neck_urdf.py makes: regenerate it first")
    lines = text.split("\n")
    start = next(i for i, s in enumerate(lines) if s.startswith("<robot "))
    end = lines.index("</robot>")
    body = lines[start + 1:end]
    ster = {m["name"]: m["vias"][0] for m in model["muscles"] if m["name"] in ("stern_mast_R", "stern_mast_L")}
    if set(ster) != {"stern_mast_R", "stern_mast_L"} or any(v["link"] != "T1" for v in ster.values()):
        fail("neck model: the sternocleidomastoid sternal points are not on T1")
    r, l = ster["stern_mast_R"]["xyz"], ster["stern_mast_L"]["xyz"]
    if abs(r[0] - l[0]) > 1e-12 or abs(r[1] - l[1]) > 1e-12 or abs(r[2] + l[2]) > 1e-12:
        fail("neck model: sternocleidomastoid sternal points are not mirror images")
    sternum = [r[0], r[1], 0.0]
    masses = {l_: model["links"][l_]["mass"] for l_ in NECK_LINKS}
    return {"model": model, "text": text, "body": body, "sternum": sternum, "masses": masses,
            "mass": sum(masses.values())}


# ---------------------------------------------------------------------------------------------
# the occupant from data
# ---------------------------------------------------------------------------------------------
def segment_inertia(m, L, rs, rt, rl, axes):
    """Principal moments from de Leva's radii (fractions of L) placed on link axes.
    axes = (sagittal, longitudinal, transverse) as unit vectors; returns the 3x3 tensor."""
    R = [[axes[k][i] for k in range(3)] for i in range(3)]
    return rotate_inertia(R, [m * (rs * L) ** 2, m * (rl * L) ** 2, m * (rt * L) ** 2])


EX, EY, EZ = [1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]
UPRIGHT = (EX, EY, EZ)      # sagittal -> x, longitudinal -> y, transverse -> z
FOOT_AXES = (EY, EX, EZ)    # foot: longitudinal antero-posterior (x), sagittal -> y


def build_occupant(name, sex, M, H, dl, geo, nk):
    """Every number of one occupant model, as plain Python data."""
    male = sex == "male"
    r_f = H / MALE_STATURE          # female: source (male) offsets scaled by the stature ratio
    k_neck = 1.0 if male else None  # female neck mass factor, below
    if not male:
        k_neck = (dl["head"]["mass"] * M) / (DL_MALE["head"]["mass"] * 73.0)
    neck_masses = {l_: k_neck * m for l_, m in nk["masses"].items()}
    neck_mass = sum(neck_masses.values())

    # ---- layout in the world (= pelvis) frame at the zero configuration; origin: mid-hip point
    l45 = scale(geo["l45_midh"], r_f)
    torso_o = add(l45, scale(geo["torso_off"], r_f))
    sternum = nk["sternum"]            # neck geometry is not scaled (female: masses only)
    L_supr = dl["trunk"]["L"]
    # T1 = torso_o + s * torso_cerv7; |T1 + sternum| = L_supr (de Leva SUPR-MIDH): solve for s
    a_ = add(torso_o, sternum)
    d_ = geo["torso_cerv7"]
    qa, qb, qc = sum(x * x for x in d_), 2 * sum(a_[i] * d_[i] for i in range(3)), sum(x * x for x in a_) - L_supr ** 2
    s_t = (-qb + math.sqrt(qb * qb - 4 * qa * qc)) / (2 * qa)
    t1 = add(torso_o, scale(d_, s_t))
    supr = add(t1, sternum)
    if abs(norm(supr) - L_supr) > 1e-12:
        fail("%s: suprasternale not at the de Leva trunk length" % name)
    u = scale(supr, 1 / norm(supr))               # de Leva trunk axis MIDH -> SUPR
    sag = [u[1], -u[0], 0.0]                      # in the sagittal plane, perpendicular to u
    trunk_axes = (sag, u, EZ)
    w_hip = geo["hip"][2] * r_f
    x_sh = (geo["acromial"][0] + geo["back_midh"][0]) * r_f
    L_msho = dl["trunk_msho"]["L"]
    y_sh = math.sqrt(L_msho ** 2 - x_sh ** 2)
    w_sh = geo["acromial"][2] * r_f
    L_ua, L_fa, L_h = dl["upper_arm"]["L"], dl["forearm"]["L"], dl["hand"]["L"]
    L_th, L_sh, L_ft = dl["thigh"]["L"], dl["shank"]["L"], dl["foot"]["L"]
    heel = [geo["heel"][0] * r_f, geo["heel"][1] * r_f, 0.0]   # from the ankle centre
    ankle_h = ANKLE_HEIGHT_H * H
    midh_h = ankle_h + L_sh + L_th                # mid-hip point above the floor, standing
    sole_y = -ankle_h                             # in the foot frame (origin at the ankle centre)

    # ---- segments
    def seg(role):
        return dl[role]

    segs = {}
    # pelvis = de Leva LPT (OMPH -> MIDH); COM on the trunk axis
    lpt, mpt, upt = seg("lpt"), seg("mpt"), seg("upt")
    m_lpt = lpt["mass"] * M
    com_p = scale(u, lpt["L"] * (1 - lpt["com"]))
    I_p = segment_inertia(m_lpt, lpt["L"], lpt["r_sag"], lpt["r_trans"], lpt["r_long"], trunk_axes)
    segs["pelvis"] = {"mass": m_lpt, "com": com_p, "I": I_p, "origin": [0.0, 0.0, 0.0],
                      "src": "de Leva LPT (%s)" % lpt["row"]}

    # limbs (right; left mirrored in z)
    m_ua = seg("upper_arm")["mass"] * M
    ua = seg("upper_arm")
    I_ua = segment_inertia(m_ua, L_ua, ua["r_sag"], ua["r_trans"], ua["r_long"], UPRIGHT)
    fa, hd = seg("forearm"), seg("hand")
    m_fa, m_hd = fa["mass"] * M, hd["mass"] * M
    I_fa = segment_inertia(m_fa, L_fa, fa["r_sag"], fa["r_trans"], fa["r_long"], UPRIGHT)
    I_hd = segment_inertia(m_hd, L_h, hd["r_sag"], hd["r_trans"], hd["r_long"], UPRIGHT)
    m_fh, com_fh, I_fh = combine([(m_fa, [0.0, -fa["com"] * L_fa, 0.0], I_fa),
                                  (m_hd, [0.0, -(L_fa + hd["com"] * L_h), 0.0], I_hd)])
    th, shk, ft = seg("thigh"), seg("shank"), seg("foot")
    m_th, m_shk, m_ft = th["mass"] * M, shk["mass"] * M, ft["mass"] * M
    I_th = segment_inertia(m_th, L_th, th["r_sag"], th["r_trans"], th["r_long"], UPRIGHT)
    I_shk = segment_inertia(m_shk, L_sh, shk["r_sag"], shk["r_trans"], shk["r_long"], UPRIGHT)
    I_ft = segment_inertia(m_ft, L_ft, ft["r_sag"], ft["r_trans"], ft["r_long"], FOOT_AXES)
    com_ft = [heel[0] + ft["com"] * L_ft, heel[1], 0.0]

    limbs = {}
    for side, sz in (("r", 1.0), ("l", -1.0)):
        sjc = [x_sh, y_sh, sz * w_sh]
        hjc = [0.0, 0.0, sz * w_hip]
        limbs[side] = {"sjc": sjc, "hjc": hjc}
        segs["upper_arm_" + side] = {"mass": m_ua, "com": [0.0, -ua["com"] * L_ua, 0.0], "I": I_ua,
                                     "origin": sjc, "src": "de Leva %s" % ua["row"]}
        segs["forearm_" + side] = {"mass": m_fh, "com": com_fh, "I": I_fh,
                                   "origin": add(sjc, [0.0, -L_ua, 0.0]),
                                   "src": "de Leva %s + %s (wrist rigid)" % (fa["row"], hd["row"])}
        segs["thigh_" + side] = {"mass": m_th, "com": [0.0, -th["com"] * L_th, 0.0], "I": I_th,
                                 "origin": hjc, "src": "de Leva %s" % th["row"]}
        segs["shank_" + side] = {"mass": m_shk, "com": [0.0, -shk["com"] * L_sh, 0.0], "I": I_shk,
                                 "origin": add(hjc, [0.0, -L_th, 0.0]), "src": "de Leva %s" % shk["row"]}
        segs["foot_" + side] = {"mass": m_ft, "com": com_ft, "I": I_ft,
                                "origin": add(hjc, [0.0, -L_th - L_sh, 0.0]), "src": "de Leva %s" % ft["row"]}

    # trunk = de Leva UPT (reduced by the difference) + MPT; the total mass is exact
    others = m_lpt + neck_mass + 2 * (m_ua + m_fh + m_th + m_shk + m_ft) + mpt["mass"] * M
    m_upt = M - others
    pct_sum = sum(n * dl[r]["mass"] for r, n in DL_WHOLE_BODY)
    m_upt_deleva = upt["mass"] * M
    com_upt = scale(u, lpt["L"] + mpt["L"] + upt["L"] * (1 - upt["com"]))
    com_mpt = scale(u, lpt["L"] + mpt["L"] * (1 - mpt["com"]))
    I_upt = segment_inertia(m_upt, upt["L"], upt["r_sag"], upt["r_trans"], upt["r_long"], trunk_axes)
    I_mpt = segment_inertia(mpt["mass"] * M, mpt["L"], mpt["r_sag"], mpt["r_trans"], mpt["r_long"], trunk_axes)
    m_tr, com_tr_w, I_tr = combine([(m_upt, com_upt, I_upt), (mpt["mass"] * M, com_mpt, I_mpt)])
    segs["trunk"] = {"mass": m_tr, "com": sub(com_tr_w, l45), "I": I_tr, "origin": l45,
                     "src": "de Leva %s (mass reduced, see 2.3) + %s" % (upt["row"], mpt["row"])}
    if m_upt <= 0.25 * m_upt_deleva:
        fail("%s: the upper trunk left after the neck difference is implausibly small (%.3f kg)" % (name, m_upt))

    # ---- vertebral levels on the trunk (trunk frame = L4/L5 origin)
    lev = {k: scale(v, r_f) for k, v in geo["levels"].items()}
    t12l1 = add(lev["L1L2"], sub(lev["L1L2"], lev["L2L3"]))   # L1 as tall as L2 (assumption)
    t1_tr = sub(t1, l45)
    t10 = add(t12l1, scale(sub(t1_tr, t12l1), 2.5 / 12.0))   # equal thoracic levels (assumption)
    l3 = scale(add(lev["L3L4"], lev["L2L3"]), 0.5)
    spinous = None
    for m_ in nk["model"]["muscles"]:
        if m_["name"] == "splen_cerv_c3thx_R":
            spinous = [v for v in m_["vias"] if v["link"] == "T1"][0]["xyz"]
    if spinous is None:
        fail("neck model: no splenius cervicis origin on T1 (thoracic spinous processes)")
    thorax_back = -spinous[0] + THORAX_SKIN          # back skin behind the spine line, thorax
    t10_post = add(t10, [-thorax_back, 0.0, 0.0])

    # ---- passive laws
    rng = geo["ranges"]

    def shoulder_law(coord):
        lo, hi = rng[coord]
        K, _ = ANDERSON["hip_adduction"]
        return {"A": K[0], "a": K[1], "hi": hi, "B": K[2], "b": K[3], "lo": lo,
                "src": "assumption: Anderson hip_adduction coefficients at the Rajagopal %s range" % coord}

    knee = law_from_anderson("knee_angle", -1)
    elbow_lo, elbow_hi = -ANDERSON["knee_angle"][1][1], rng["elbow_flex_r"][1]
    elbow = {"A": knee["A"], "a": knee["a"], "hi": elbow_hi, "B": knee["B"], "b": knee["b"], "lo": elbow_lo,
             "src": "assumption: Anderson knee_angle coefficients, limits at %.2f (knee's hyperextension) and"
                    " %.4f rad (Rajagopal elbow_flex_r max)" % (elbow_lo, elbow_hi)}
    laws_r = {
        "L4-L5": {"x": law_from_anderson("lumbar_bending"), "y": law_from_anderson("lumbar_rotation"),
                  "z": law_from_anderson("lumbar_extension")},
        "hip": {"x": law_from_anderson("hip_adduction"), "y": law_from_anderson("hip_rotation"),
                "z": law_from_anderson("hip_flexion")},
        "shoulder": {"x": shoulder_law("arm_add_r"), "y": shoulder_law("arm_rot_r"), "z": shoulder_law("arm_flex_r")},
        "knee": {"": knee}, "ankle": {"": law_from_anderson("ankle_angle")}, "elbow": {"": elbow},
    }

    def laws_for(kind, side):
        out = {}
        for ax, law in laws_r[kind].items():
            out[ax] = flip(law) if side == "l" and ax in ("x", "y") else dict(law)
        return out

    # ---- joints (parent, child, origin in the parent link frame, type, axis, laws)
    joints = [{"name": "L4-L5", "parent": "pelvis", "child": "trunk", "origin": l45, "type": "spherical",
               "laws": laws_for("L4-L5", "r")},
              {"name": "T1-trunk", "parent": "trunk", "child": "T1", "origin": t1_tr, "type": "fixed"}]
    for side in ("r", "l"):
        sjc, hjc = limbs[side]["sjc"], limbs[side]["hjc"]
        joints += [
            {"name": "shoulder_" + side, "parent": "trunk", "child": "upper_arm_" + side,
             "origin": sub(sjc, l45), "type": "bushing", "laws": laws_for("shoulder", side)},
            {"name": "elbow_" + side, "parent": "upper_arm_" + side, "child": "forearm_" + side,
             "origin": [0.0, -L_ua, 0.0], "type": "revolute", "axis": EZ, "laws": laws_for("elbow", side)},
            {"name": "hip_" + side, "parent": "pelvis", "child": "thigh_" + side, "origin": hjc,
             "type": "spherical", "laws": laws_for("hip", side)},
            {"name": "knee_" + side, "parent": "thigh_" + side, "child": "shank_" + side,
             "origin": [0.0, -L_th, 0.0], "type": "revolute", "axis": [0.0, 0.0, -1.0],
             "laws": laws_for("knee", side)},
            {"name": "ankle_" + side, "parent": "shank_" + side, "child": "foot_" + side,
             "origin": [0.0, -L_sh, 0.0], "type": "revolute", "axis": EZ, "laws": laws_for("ankle", side)}]
    curve_worst = 0.0
    for j in joints:
        for ax, law in j.get("laws", {}).items():
            pts, worst = curve_points(law, "%s %s axis %s" % (name, j["name"], ax or "q"))
            law["points"] = pts
            curve_worst = max(curve_worst, worst)
        if j["type"] == "revolute":
            pts = j["laws"][""]["points"]
            j["limit"] = (pts[0][0], pts[-1][0])

    # ---- contact surfaces (link frames)
    geoms = []
    r_b = BUTTOCK_RADIUS
    for side, sz in (("r", 1.0), ("l", -1.0)):
        geoms.append({"link": "pelvis", "name": "buttock_" + side, "type": "sphere", "r": r_b,
                      "xyz": [-BUTTOCK_BACK * r_f, -(BUTTOCK_DEPTH * r_f - r_b),
                              sz * (HIP_BREADTH_H * H / 2 - r_b)]})
    fx, fy, fr, fw = PELVIS_FRONT
    geoms.append({"link": "pelvis", "name": "pelvis_front", "type": "capsule", "r": fr,
                  "len": 2 * (fw * r_f - fr), "xyz": [fx * r_f, fy * r_f, 0.0], "axis": "z"})
    r_th = math.sqrt(m_th / (DENSITY["thigh"] * math.pi * L_th))
    r_shk = math.sqrt(m_shk / (DENSITY["shank"] * math.pi * L_sh))
    for side in ("r", "l"):
        geoms.append({"link": "thigh_" + side, "name": "thigh_" + side, "type": "capsule", "r": r_th,
                      "len": L_th - 2 * r_th, "xyz": [0.0, -L_th / 2, 0.0], "axis": "y"})
        geoms.append({"link": "shank_" + side, "name": "shank_" + side, "type": "capsule", "r": r_shk,
                      "len": L_sh - 2 * r_shk, "xyz": [0.0, -L_sh / 2, 0.0], "axis": "y"})
        t_sole = ankle_h + heel[1]          # from the sole up to the heel-toe line
        if t_sole <= 0:
            fail("%s: the heel point lies below the sole" % name)
        geoms.append({"link": "foot_" + side, "name": "sole_" + side, "type": "box",
                      "size": [L_ft, t_sole, FOOT_BREADTH_H * H],
                      "xyz": [heel[0] + L_ft / 2, sole_y + t_sole / 2, 0.0]})
    back_len = 2 * (BACK_HALF_WIDTH * r_f - BACK_RADIUS)
    spin_tr = add(t1_tr, spinous[:2] + [0.0])
    for gname, centre in (("back_upper", add(spin_tr, [-THORAX_SKIN + BACK_RADIUS, 0.0, 0.0])),
                          ("back_t10", add(t10_post, [BACK_RADIUS, 0.0, 0.0])),
                          ("back_lumbar", add(l3, [-LUMBAR_BACK + BACK_RADIUS, 0.0, 0.0]))):
        centre[2] = 0.0
        geoms.append({"link": "trunk", "name": gname, "type": "capsule", "r": BACK_RADIUS,
                      "len": back_len, "xyz": centre, "axis": "z"})
    chest = add(spin_tr, [-THORAX_SKIN + CHEST_DEPTH_H * H - BACK_RADIUS, 0.0, 0.0])
    chest[2] = 0.0
    geoms.append({"link": "trunk", "name": "chest", "type": "capsule", "r": BACK_RADIUS,
                  "len": back_len, "xyz": chest, "axis": "z"})
    r_shoulder = SHOULDER_BREADTH_H * H / 2 - w_sh
    for side, sz in (("r", 1.0), ("l", -1.0)):
        geoms.append({"link": "trunk", "name": "shoulder_" + side, "type": "sphere", "r": r_shoulder,
                      "xyz": sub(limbs[side]["sjc"], l45)})
    geoms.append({"link": "head", "name": "head_back", "type": "sphere", "r": HEAD_RADIUS,
                  "xyz": list(nk["model"]["links"]["head"]["com"])})

    points = [("l4l5", "pelvis", l45), ("pelvis_com", "pelvis", com_p),
              ("trunk_com", "trunk", segs["trunk"]["com"]), ("t10_posterior", "trunk", t10_post)]

    # ---- whole-body COM, standing (zero configuration), and the pure de Leva figure
    world = {}
    for k, sg in segs.items():
        world[k] = (sg["mass"], add(sg["origin"], sg["com"]))
    nm = nk["model"]
    t1_world = t1
    for l_ in NECK_LINKS:
        o = sub(nm["origin"][l_], nm["origin"]["T1"])
        world[l_] = (neck_masses[l_], add(add(t1_world, o), nm["links"][l_]["com"]))
    m_all = sum(v[0] for v in world.values())
    com_all = [sum(v[0] * v[1][i] for v in world.values()) / m_all for i in range(3)]
    pure = deleva_com_height(dl, M, H)
    return {"name": name, "sex": sex, "M": M, "H": H, "r_f": r_f, "k_neck": k_neck,
            "neck_masses": neck_masses, "neck_mass": neck_mass, "segs": segs, "joints": joints,
            "geoms": geoms, "points": points, "s_t": s_t, "t1": t1, "supr": supr, "l45": l45,
            "torso_o": torso_o, "u": u, "midh_h": midh_h, "ankle_h": ankle_h, "heel": heel,
            "m_upt": m_upt, "m_upt_deleva": m_upt_deleva, "deleva_head": dl["head"]["mass"] * M, "pct_sum": pct_sum, "com_all": com_all,
            "m_all": m_all, "com_height": com_all[1] + midh_h, "deleva_com_height": pure,
            "curve_worst": curve_worst, "sjc": limbs["r"]["sjc"], "t10": t10, "t12l1": t12l1,
            "r_th": r_th, "r_shk": r_shk, "r_shoulder": r_shoulder, "thorax_back": thorax_back,
            "elbow": (elbow_lo, elbow_hi), "spinous": spinous,
            "lengths": {"L_ua": L_ua, "L_fa": L_fa, "L_h": L_h, "L_th": L_th, "L_sh": L_sh, "L_ft": L_ft,
                        "L_supr": L_supr, "L_msho": L_msho}}


def deleva_com_height(dl, M, H):
    """Standing whole-body COM height of de Leva's own subject (every segment de Leva's, joint
    centres stacked vertically from the floor: ankle at 0.039 H, shank KJC-AJC, thigh, trunk
    SUPR-MIDH with its three parts, shoulders MSHO-MIDH, head VERT-CERV above CERV-MIDH)."""
    y_a = ANKLE_HEIGHT_H * H
    y_k = y_a + dl["shank"]["L"]
    y_h = y_k + dl["thigh"]["L"]
    y_s = y_h + dl["trunk_msho"]["L"]
    y_c = y_h + dl["trunk_cerv"]["L"]
    parts = [
        (dl["foot"]["mass"] * 2, y_a + 0.0),   # foot COM at the ankle height (see docs 2.7)
        (dl["shank"]["mass"] * 2, y_k - dl["shank"]["com"] * dl["shank"]["L"]),
        (dl["thigh"]["mass"] * 2, y_h - dl["thigh"]["com"] * dl["thigh"]["L"]),
        (dl["lpt"]["mass"], y_h + dl["lpt"]["L"] * (1 - dl["lpt"]["com"])),
        (dl["mpt"]["mass"], y_h + dl["lpt"]["L"] + dl["mpt"]["L"] * (1 - dl["mpt"]["com"])),
        (dl["upt"]["mass"], y_h + dl["trunk"]["L"] - dl["upt"]["com"] * dl["upt"]["L"]),
        (dl["upper_arm"]["mass"] * 2, y_s - dl["upper_arm"]["com"] * dl["upper_arm"]["L"]),
        (dl["forearm"]["mass"] * 2, y_s - dl["upper_arm"]["L"] - dl["forearm"]["com"] * dl["forearm"]["L"]),
        (dl["hand"]["mass"] * 2, y_s - dl["upper_arm"]["L"] - dl["forearm"]["L"] - dl["hand"]["com"] * dl["hand"]["L"]),
        (dl["head_alt"]["mass"], y_c + dl["head_alt"]["L"] * (1 - dl["head_alt"]["com"])),
    ]
    return sum(m * y for m, y in parts) / sum(m for m, _ in parts)


DL_MALE = None  # de Leva rows of the male, set in build_all (the female neck factor needs them)


def build_all(data_dir):
    global DL_MALE
    table = read_deleva(data_dir)
    geo = source_geometry(data_dir)
    nk = neck_source(data_dir)
    DL_MALE = deleva_rows(table, "male")
    occupants = []
    for name, sex, M, H in SUBJECTS:
        dl = deleva_rows(table, sex)
        occupants.append(build_occupant(name, sex, M, H, dl, geo, nk))
    return occupants, geo, nk


# ---------------------------------------------------------------------------------------------
# URDF text
# ---------------------------------------------------------------------------------------------
def inertia_attrs(I):
    return 'ixx="%s" ixy="%s" ixz="%s" iyy="%s" iyz="%s" izz="%s"' % (
        fmt(I[0][0]), fmt(I[0][1]), fmt(I[0][2]), fmt(I[1][1]), fmt(I[1][2]), fmt(I[2][2]))


def law_text(law, ax, indent):
    pts = " ".join("%s %s" % (fmt(d), fmt(m)) for d, m in law["points"])
    axis = 'axis="%s" ' % ax if ax else ""
    return ['%s<occ:passive %sdamping="%s" lower="%s" upper="%s">' % (
                indent, axis, fmt(PASSIVE_DAMPING), fmt(law["lo"]), fmt(law["hi"])),
            '%s  <occ:curve symmetry="two-sided" points="%s"/>' % (indent, pts),
            "%s</occ:passive>" % indent]


def geom_text(g):
    o = ['    <collision name="%s">' % g["name"]]
    rpy = "0 0 0"
    if g["type"] == "capsule" and g["axis"] == "y":
        rpy = fmt(math.pi / 2) + " 0 0"
    o.append('      <origin xyz="%s" rpy="%s"/>' % (vec(clean(g["xyz"])), rpy))
    if g["type"] == "sphere":
        o.append('      <geometry><sphere radius="%s"/></geometry>' % fmt(g["r"]))
    elif g["type"] == "box":
        o.append('      <geometry><box size="%s"/></geometry>' % vec(g["size"]))
    else:
        o.append('      <geometry><cylinder radius="%s" length="%s"/></geometry>' % (fmt(g["r"]), fmt(g["len"])))
        o.append("      <occ:capsule/>")
    o.append("    </collision>")
    return o


def link_text(name, sg, geoms, note):
    o = ["", "  <!-- %s -->" % note, '  <link name="%s">' % name, "    <inertial>",
         '      <origin xyz="%s" rpy="0 0 0"/>' % vec(clean(sg["com"])),
         '      <mass value="%s"/>' % fmt(sg["mass"]),
         "      <inertia %s/>" % inertia_attrs(sg["I"]), "    </inertial>"]
    for g in geoms:
        if g["link"] == name:
            o += geom_text(g)
    o.append("  </link>")
    return o


def joint_text(j):
    o = []
    if j["type"] == "fixed":
        o.append('  <joint name="%s" type="fixed">' % j["name"])
    elif j["type"] in ("spherical", "bushing"):
        o.append('  <joint name="%s" type="floating">' % j["name"])
    else:
        o.append('  <joint name="%s" type="revolute">' % j["name"])
    o.append('    <parent link="%s"/>' % j["parent"])
    o.append('    <child link="%s"/>' % j["child"])
    o.append('    <origin xyz="%s" rpy="0 0 0"/>' % vec(clean(j["origin"])))
    if j["type"] == "spherical":
        o.append('    <occ:spherical order="zxy"/>')
        for ax in ("x", "y", "z"):
            o += law_text(j["laws"][ax], ax, "    ")
    elif j["type"] == "bushing":
        o.append('    <occ:bushing/>')
        for ax in ("x", "y", "z"):
            o += law_text(j["laws"][ax], ax, "    ")
        for ax in ("tx", "ty", "tz"):
            o.append('    <occ:passive axis="%s" stiffness="%s" damping="%s"/>' % (
                ax, fmt(SHOULDER_GIRDLE_STIFFNESS), fmt(SHOULDER_GIRDLE_DAMPING)))
    elif j["type"] == "revolute":
        o.append('    <axis xyz="%s"/>' % vec(j["axis"]))
        o.append('    <limit lower="%s" upper="%s" effort="%s" velocity="%s"/>' % (
            fmt(j["limit"][0]), fmt(j["limit"][1]), fmt(MOMENT_CAP), fmt(LIMIT_VELOCITY)))
        o += law_text(j["laws"][""], "", "    ")
    o.append("  </joint>")
    return o


def neck_block(occ, nk):
    """The neck model's lines between <robot> and </robot>, verbatim for the male except the
    contact surfaces added to the neck links (the back of the head); for the female also the mass
    and inertia lines of the nine neck links scaled by k_neck."""
    out, link = [], None
    k = occ["k_neck"]
    for line in nk["body"]:
        s = line.strip()
        if s.startswith("<link name="):
            link = s.split('"')[1]
        elif s == "</link>":
            for g in occ["geoms"]:
                if g["link"] == link:
                    out += geom_text(g)
            link = None
        if k != 1.0 and link in NECK_LINKS and s.startswith("<mass value="):
            line = '      <mass value="%s"/>' % fmt(occ["neck_masses"][link])
        elif link in NECK_LINKS and s.startswith("<inertia "):
            I = nk["model"]["links"][link]["inertia"]
            line = ('      <inertia ixx="%s" ixy="0" ixz="0" iyy="%s" iyz="0" izz="%s"/>'
                    % (fmt(k * I[0]), fmt(k * I[1]), fmt(k * I[2])))
        out.append(line)
    return out


def urdf_text(occ, nk, data_dir):
    name = "occupant_" + occ["name"]
    segs, geoms = occ["segs"], occ["geoms"]
    o = ['<?xml version="1.0" encoding="utf-8"?>', "<!--"]
    o.append("  %s: occusim full-body seated occupant, 50th percentile %s (de Leva 1996 reference" % (name, occ["sex"]))
    o.append("  subject, %s kg, %s m)." % (fmt(occ["M"]), fmt(occ["H"])))
    o.append("  GENERATED by tools/gen_occupant_urdf.py: DO NOT EDIT. Change the generator or its data")
    o.append("  and regenerate (python3 tools/gen_occupant_urdf.py; check with its check option).")
    o.append("  Inputs (sha256):")
    for rel, role in INPUTS:
        o.append("    data/%s  %s" % (rel.replace(os.sep, "/"), sha256(os.path.join(data_dir, rel))))
        o.append("        (%s)" % role)
    o.append("    models/neck_m50.urdf  %s" % sha256(NECK_URDF))
    o.append("        (head-neck chain, rebuilt by tools/gen_neck_urdf.py from its own inputs)")
    o.append("  Units: SI. Axes: OpenSim anatomical axes in every link frame (x anterior, y superior,")
    o.append("  z right); all link frames parallel to the world at the zero configuration (standing,")
    o.append("  arms hanging, feet flat). World frame = pelvis frame, origin at the mid-hip point;")
    o.append("  the floor is %s m below it when standing. Each link frame's origin is at its" % fmt(occ["midh_h"]))
    o.append("  proximal joint centre (trunk: L4/L5; neck links as in neck_m50.urdf).")
    o.append("  Joints: ball joints (zxy: z flexion-extension, x ab/adduction or lateral bending, y axial")
    o.append("  rotation), shoulders the same rotations on a bushing whose translations (the shoulder")
    o.append("  girdle, an assumption) are springs of %s N/m and %s N s/m, hinge elbows (+ flexion)," % (
        fmt(SHOULDER_GIRDLE_STIFFNESS), fmt(SHOULDER_GIRDLE_DAMPING)))
    o.append("  knees (+ flexion), ankles (+ dorsiflexion); the")
    o.append("  left-side x and y laws are mirror images of the right. Passive laws: occ:curve sampled")
    o.append("  from Anderson & Pandy 1999 exponential limit moments (shoulder, elbow: analogues, an")
    o.append("  assumption) up to %s N m, damping %s N m s/rad. docs/models.md section 2 gives every" % (fmt(MOMENT_CAP), fmt(PASSIVE_DAMPING)))
    o.append("  number with its source or assumption.")
    if occ["k_neck"] != 1.0:
        o.append("  Neck: the neck_m50 chain with its geometry, joints and muscles unchanged and every")
        o.append("  neck-link mass and inertia scaled by %s (de Leva female / male head+neck mass)." % fmt(occ["k_neck"]))
    o.append("-->")
    o.append('<robot name="%s" xmlns:occ="%s">' % (name, OCC_NS))
    o += link_text("pelvis", segs["pelvis"], geoms,
                   "pelvis with sacrum: de Leva lower trunk (LPT, omphalion to mid-hip); root link")
    j = {x["name"]: x for x in occ["joints"]}
    o += link_text("trunk", segs["trunk"], geoms,
                   "upper trunk (lumbar vertebrae above L4, thorax, shoulder girdle): de Leva UPT + MPT,"
                   " UPT reduced so that the total mass is exact")
    o += joint_text(j["L4-L5"])
    o.append("")
    o.append("  <!-- T1 of the neck chain, rigidly on the trunk at the scaled passenger torso-to-cerv7 offset -->")
    o += joint_text(j["T1-trunk"])
    o.append("")
    o.append("  <!-- ===== head-neck chain of models/neck_m50.urdf (links, joints, head_cg, muscles), verbatim")
    o.append("       but for the contact sphere on the head%s. T1 is no longer a driven base: its mass is part" %
             ("" if occ["k_neck"] == 1.0 else " and every neck-link mass and inertia times %s" % fmt(occ["k_neck"])))
    o.append("       of the body and of the trunk budget (the comments inside are the neck model's) ===== -->")
    o += neck_block(occ, nk)
    o.append("  <!-- ===== end of the head-neck chain ===== -->")
    for side in ("r", "l"):
        S = "right" if side == "r" else "left"
        o += link_text("upper_arm_" + side, segs["upper_arm_" + side], geoms, "%s upper arm: de Leva" % S)
        o += joint_text(j["shoulder_" + side])
        o += link_text("forearm_" + side, segs["forearm_" + side], geoms,
                       "%s forearm with hand (wrist rigid): de Leva forearm + hand" % S)
        o += joint_text(j["elbow_" + side])
        o += link_text("thigh_" + side, segs["thigh_" + side], geoms, "%s thigh: de Leva" % S)
        o += joint_text(j["hip_" + side])
        o += link_text("shank_" + side, segs["shank_" + side], geoms, "%s shank: de Leva (KJC-AJC)" % S)
        o += joint_text(j["knee_" + side])
        o += link_text("foot_" + side, segs["foot_" + side], geoms, "%s foot: de Leva" % S)
        o += joint_text(j["ankle_" + side])
    o.append("")
    o.append("  <!-- named points (head_cg is the neck model's, above) -->")
    for pn, link, p in occ["points"]:
        o.append('  <occ:point name="%s" link="%s" xyz="%s"/>' % (pn, link, vec(clean(p))))
    o.append("</robot>")
    return "\n".join(o) + "\n"


# ---------------------------------------------------------------------------------------------
# postures
# ---------------------------------------------------------------------------------------------
# (file, description lines, {joint: value or [x, y, z]} in degrees, right side; left mirrored)
POSTURES = [
    ("car_seated", [
        "Car seated: thighs raised ~15 deg above horizontal, knees 65 deg, feet on the floor/pedals,",
        "hands at the steering wheel. The angles assume the rig (or the settling) tilts the pelvis",
        "posteriorly by 35 deg from standing; with a fixed upright pelvis, `gravity: {reclined: 35 deg}`",
        "gives the same body-gravity relation. Trunk 10 deg flexed on the pelvis: reclined 25 deg."],
     {"L4-L5": [0, 0, -10], "hip": [-5, 0, 70], "knee": 65, "ankle": -25, "shoulder": [0, 0, 45], "elbow": 60}),
    ("upright_sled", [
        "Upright seated on a rigid sled seat (NBDL-type): pelvis and trunk upright, hips and knees",
        "at 90 deg, shanks vertical, feet flat, forearms resting on the thighs."],
     {"L4-L5": [0, 0, 0], "hip": [-5, 0, 90], "knee": 90, "ankle": 0, "shoulder": [0, 0, 20], "elbow": 70}),
    ("kneeling_seated", [
        "Kneeling-seated (motion platform, pelvis clamped): thighs 30 deg below horizontal, shins on",
        "the knee support 40 deg below horizontal, feet hanging in plantarflexion, trunk upright,",
        "arms crossed over the chest."],
     {"L4-L5": [0, 0, 0], "hip": [-5, 0, 60], "knee": 110, "ankle": -30, "shoulder": [20, 0, 30], "elbow": 110}),
    ("supine", [
        "Supine, lying on the back (the scenario sets gravity: supine, anterior up): body straight,",
        "knees and elbows slightly flexed, feet relaxed in plantarflexion, neck neutral."],
     {"L4-L5": [0, 0, 0], "hip": [0, 0, 0], "knee": 5, "ankle": -20, "shoulder": [0, 0, 0], "elbow": 10}),
    ("prone", [
        "Prone, lying face down (the scenario sets gravity: prone): body straight, feet plantarflexed",
        "with the instep on the table, elbows slightly flexed, neck neutral."],
     {"L4-L5": [0, 0, 0], "hip": [0, 0, 0], "knee": 0, "ankle": -40, "shoulder": [0, 0, 0], "elbow": 10}),
]


def posture_entries(spec):
    """[(joint, value)] with left-side x and y mirrored."""
    out = []
    for kind in ("L4-L5", "hip", "knee", "ankle", "shoulder", "elbow"):
        v = spec[kind]
        if kind == "L4-L5":
            out.append((kind, v))
            continue
        for side in ("r", "l"):
            if isinstance(v, list) and side == "l":
                out.append(("%s_%s" % (kind, side), [-v[0], -v[1], v[2]]))
            else:
                out.append(("%s_%s" % (kind, side), v))
    return out


def deg(x):
    return "%g" % x if x != 0 else "0"


def posture_text(name, desc, spec):
    o = ["# %s: default posture of the occusim occupant models (occupant_m50, occupant_f50)." % name,
         "# GENERATED by tools/gen_occupant_urdf.py: DO NOT EDIT (docs/models.md 2.8).",
         "#"]
    o += ["# " + s for s in desc]
    o += ["#",
          "# The scenario `posture:` mapping (docs/formats.md 2): joint -> [x, y, z] for ball joints,",
          "# one angle for hinges, in degrees. Joint conventions (docs/models.md 2.5): z flexion (+)",
          "# for hips and shoulders, extension (+) for L4-L5; x adduction (+) on the right, abduction",
          "# (+) on the left; knees and elbows + flexion; ankles + dorsiflexion. Joints not listed",
          "# (the neck) start at 0. Append this block to a scenario, or copy it.",
          "posture:", "  units: deg"]
    for j, v in posture_entries(spec):
        if isinstance(v, list):
            o.append("  %s: [%s]" % (j, ", ".join(deg(x) for x in v)))
        else:
            o.append("  %s: %s" % (j, deg(v)))
    return "\n".join(o) + "\n"


# ---------------------------------------------------------------------------------------------
# validation of the generated text (parsed back)
# ---------------------------------------------------------------------------------------------
def floats(s, n, what):
    try:
        v = [float(x) for x in s.split()]
    except (AttributeError, ValueError):
        fail("%s: not numbers: %r" % (what, s))
    if len(v) != n or not all(math.isfinite(x) for x in v):
        fail("%s: expected %d finite numbers, got %r" % (what, n, s))
    return v


def element_eq(a, b, scale_mass=1.0, path=""):
    """Same tag, attributes (masses/inertias of neck links compared after scaling) and children."""
    if a.tag != b.tag:
        fail("neck element %s: tag %s vs %s" % (path, a.tag, b.tag))
    if a.tag in ("mass", "inertia") and scale_mass != 1.0:
        for k in b.attrib:
            va, vb = float(a.get(k)), float(b.get(k)) * scale_mass
            if abs(va - vb) > 1e-14 * max(1.0, abs(vb)):
                fail("neck element %s/%s: %s = %r, expected %r" % (path, a.tag, k, va, vb))
        if set(a.attrib) != set(b.attrib):
            fail("neck element %s/%s: attributes differ" % (path, a.tag))
    elif a.attrib != b.attrib:
        fail("neck element %s: attributes %r vs %r" % (path, a.attrib, b.attrib))
    ca, cb = [c for c in a if c.tag != "collision"], list(b)
    if len(ca) != len(cb):
        fail("neck element %s: %d children vs %d" % (path, len(ca), len(cb)))
    for x, y in zip(ca, cb):
        element_eq(x, y, scale_mass, path + "/" + x.tag.replace("{%s}" % OCC_NS, "occ:"))


def validate(text, occ, nk):
    try:
        root = ET.fromstring(text.encode("utf-8"))
    except ET.ParseError as e:
        fail("URDF is not well-formed XML: %s" % e)
    occ_ns = "{%s}" % OCC_NS
    name = "occupant_" + occ["name"]
    if root.tag != "robot" or root.get("name") != name:
        fail("root element must be <robot name='%s'>" % name)
    links = {}
    for el in root.findall("link"):
        n = el.get("name")
        if n in links:
            fail("duplicate link %s" % n)
        inert = el.find("inertial")
        m = float(inert.find("mass").get("value"))
        ie = inert.find("inertia")
        I = {k: float(ie.get(k)) for k in ("ixx", "ixy", "ixz", "iyy", "iyz", "izz")}
        if not (m > 0) or not all(math.isfinite(x) for x in I.values()):
            fail("link %s: mass or inertia not finite and positive" % n)
        T = [[I["ixx"], I["ixy"], I["ixz"]], [I["ixy"], I["iyy"], I["iyz"]], [I["ixz"], I["iyz"], I["izz"]]]
        ev = eigen_sym(T)
        if ev[0] <= 0:
            fail("link %s: inertia not positive definite (eigenvalues %r)" % (n, ev))
        if ev[0] + ev[1] < ev[2]:
            fail("link %s: inertia violates the triangle inequality (principal moments %r)" % (n, ev))
        com = floats(inert.find("origin").get("xyz"), 3, "link %s COM" % n)
        geoms = []
        for c in el.findall("collision"):
            g = c.find("geometry")
            shapes = list(g)
            if len(shapes) != 1:
                fail("link %s: collision with %d shapes" % (n, len(shapes)))
            sh = shapes[0]
            vals = [float(v) for k, v in sh.attrib.items()] if sh.tag != "box" else floats(sh.get("size"), 3, "box")
            if min(vals) <= 0:
                fail("link %s: collision %s has a non-positive size" % (n, c.get("name")))
            if sh.tag == "cylinder" and c.find(occ_ns + "capsule") is None:
                fail("link %s: cylinder %s is not marked as a capsule" % (n, c.get("name")))
            geoms.append(c.get("name"))
        links[n] = {"mass": m, "com": com, "geoms": geoms}
    total = sum(l_["mass"] for l_ in links.values())
    if abs(total - occ["M"]) > 1e-9:
        fail("total mass %.12f kg, expected %s kg (within 1e-9)" % (total, fmt(occ["M"])))
    for l_ in NECK_LINKS:
        if l_ not in links:
            fail("neck link %s missing" % l_)

    joints, parent_of, dof = {}, {}, 0
    for el in root.findall("joint"):
        n = el.get("name")
        if n in joints:
            fail("duplicate joint %s" % n)
        p, c = el.find("parent").get("link"), el.find("child").get("link")
        if p not in links or c not in links or c in parent_of:
            fail("joint %s: bad parent/child %s -> %s" % (n, p, c))
        parent_of[c] = p
        t = el.get("type")
        if t == "floating":
            if el.find(occ_ns + "spherical") is not None:
                dof += 3
            elif el.find(occ_ns + "bushing") is not None and n.startswith("shoulder_"):
                dof += 6
            else:
                fail("joint %s: floating without occ:spherical (or occ:bushing at a shoulder)" % n)
        elif t == "revolute":
            lim = el.find("limit")
            lo, hi = float(lim.get("lower")), float(lim.get("upper"))
            joints[n] = {"limit": (lo, hi)}
            dof += 1
        elif t != "fixed":
            fail("joint %s: unexpected type %s" % (n, t))
        for pe in el.findall(occ_ns + "passive"):
            cv = pe.find(occ_ns + "curve")
            if cv is None:
                continue
            v = floats(cv.get("points"), len(cv.get("points").split()), "joint %s curve" % n)
            xs, ys = v[0::2], v[1::2]
            if any(xs[k + 1] <= xs[k] for k in range(len(xs) - 1)) or any(ys[k + 1] < ys[k] for k in range(len(ys) - 1)):
                fail("joint %s axis %s: curve not monotone" % (n, pe.get("axis")))
            if not (ys[0] < 0 < ys[-1]):
                fail("joint %s axis %s: curve does not restore on both sides" % (n, pe.get("axis")))
        joints.setdefault(n, {})
    roots = [l_ for l_ in links if l_ not in parent_of]
    if roots != ["pelvis"]:
        fail("root links %r, expected ['pelvis']" % roots)
    if dof != N_DOF:
        fail("%d degrees of freedom, documented %d" % (dof, N_DOF))
    for jn in NECK_JOINTS:
        if jn not in joints:
            fail("neck joint %s missing" % jn)

    # the neck: every neck element equal to neck_m50.urdf's (female: masses, inertias scaled)
    nroot = ET.fromstring(nk["text"].encode("utf-8"))
    for tag, key in (("link", NECK_LINKS), ("joint", NECK_JOINTS)):
        mine = {e.get("name"): e for e in root.findall(tag)}
        for e in nroot.findall(tag):
            element_eq(mine[e.get("name")], e, occ["k_neck"], "%s %s" % (tag, e.get("name")))
    mine_m = root.findall(occ_ns + "muscle")
    neck_m = nroot.findall(occ_ns + "muscle")
    if len(mine_m) != len(neck_m) or len(neck_m) != neck.N_MUSCLES:
        fail("%d muscles, the neck model has %d" % (len(mine_m), len(neck_m)))
    for a, b in zip(mine_m, neck_m):
        element_eq(a, b, 1.0, "muscle %s" % b.get("name"))
    pts = {p.get("name"): p for p in root.findall(occ_ns + "point")}
    for need in ("head_cg", "l4l5", "t10_posterior", "pelvis_com", "trunk_com"):
        if need not in pts or pts[need].get("link") not in links:
            fail("point %s missing or on an unknown link" % need)
    if floats(pts["pelvis_com"].get("xyz"), 3, "pelvis_com") != links["pelvis"]["com"]:
        fail("pelvis_com is not at the pelvis COM")
    if floats(pts["trunk_com"].get("xyz"), 3, "trunk_com") != links["trunk"]["com"]:
        fail("trunk_com is not at the trunk COM")
    geoms = [g for l_ in links.values() for g in l_["geoms"]]
    for need in ("buttock_r", "buttock_l", "thigh_r", "thigh_l", "back_upper", "back_t10", "back_lumbar",
                 "shoulder_r", "shoulder_l", "head_back", "sole_r", "sole_l"):
        if need not in geoms:
            fail("contact surface %s missing" % need)
    if "\r" in text or "\t" in text:
        fail("output must use LF line ends and no tabs")
    return {"total": total, "dof": dof, "revolute": {k: v["limit"] for k, v in joints.items() if "limit" in v},
            "joints": set(joints), "n_links": len(links)}


def validate_postures(texts, checks):
    """Every posture joint exists in both models, with the right number of values, inside the
    hinges' hard limits."""
    for fname, text in texts.items():
        for chk in checks:
            seen = set()
            for line in text.split("\n"):
                if not line.startswith("  ") or line.strip().startswith("units"):
                    continue
                j, v = [s.strip() for s in line.split(":", 1)]
                if j in seen:
                    fail("%s: joint %s twice" % (fname, j))
                seen.add(j)
                if j not in chk["joints"]:
                    fail("%s: joint %s is not in the model" % (fname, j))
                if v.startswith("["):
                    vals = [float(x) for x in v.strip("[]").split(",")]
                    if len(vals) != 3:
                        fail("%s: %s needs 3 angles" % (fname, j))
                else:
                    q = math.radians(float(v))
                    if j not in chk["revolute"]:
                        fail("%s: %s takes 3 angles" % (fname, j))
                    lo, hi = chk["revolute"][j]
                    if not lo < q < hi:
                        fail("%s: %s = %s deg outside the hard limits [%.1f, %.1f] deg"
                             % (fname, j, v, math.degrees(lo), math.degrees(hi)))


def run_reader(path):
    """`occusim check` on the file when the binary is built; returns a note for the report."""
    if not os.access(OCC_BINARY, os.X_OK):
        return "build/occusim not built: occusim check skipped"
    r = subprocess.run([OCC_BINARY, "check", path], stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                       universal_newlines=True)
    if r.returncode != 0:
        fail("occusim check %s failed (status %d): %s" % (path, r.returncode, r.stdout.strip()))
    return "occusim check: ok"


# ---------------------------------------------------------------------------------------------
# report and tables
# ---------------------------------------------------------------------------------------------
def g6(x):
    s = "%.6g" % x
    return "0" if s in ("0", "-0") else s


def pos(v, nd=4):
    out = []
    for x in v:
        t = ("%.*f" % (nd, x))
        out.append("0" if float(t) == 0 else t)
    return " ".join(out)


def report(occs, geo, nk, notes):
    out = io.StringIO()
    w = out.write
    w("L4/L5 relative to the mid-hip point (Christophy L4/L5, Rajagopal hips): %s m\n" % pos(geo["l45_midh"]))
    w("Rajagopal lumbar joint relative to Christophy L4/L5: %s m (Christophy L3/L4 at %s)\n"
      % (pos(sub(geo["back_midh"], geo["l45_midh"])), pos(geo["levels"]["L3L4"])))
    w("passenger neck scale vs Mortensen (cerv7 joint_loc_in_child x): %.4f\n" % geo["neck_pass_scale"])
    for o in occs:
        w("\n== occupant_%s (%s, %g kg, %g m)\n" % (o["name"], o["sex"], o["M"], o["H"]))
        w("total mass %.12f kg (model links), de Leva mass percentages sum to %.2f %%\n" % (o["m_all"], 100 * o["pct_sum"]))
        w("torso-to-cerv7 scale s = %.5f; T1 %s m, suprasternale %s m from the mid-hip point\n"
          % (o["s_t"], pos(o["t1"]), pos(o["supr"])))
        w("neck chain (T1..head) %.4f kg (factor %.5f); de Leva head+neck %.4f kg; UPT %.4f kg of de Leva's %.4f kg\n"
          % (o["neck_mass"], o["k_neck"], o["deleva_head"], o["m_upt"], o["m_upt_deleva"]))
        w("standing: mid-hip %.4f m, ankle %.4f m above the floor; T1 %.4f m; head COM %.4f m\n"
          % (o["midh_h"], o["ankle_h"], o["t1"][1] + o["midh_h"],
             o["midh_h"] + o["t1"][1] + (nk["model"]["origin"]["head"][1] - nk["model"]["origin"]["T1"][1])
             + nk["model"]["links"]["head"]["com"][1]))
        w("whole-body COM standing: %s m (world), height %.4f m = %.4f H; pure de Leva %.4f m (diff %+.1f mm)\n"
          % (pos(o["com_all"]), o["com_height"], o["com_height"] / o["H"], o["deleva_com_height"],
             1000 * (o["com_height"] - o["deleva_com_height"])))
        w("curves: worst interpolation error %.3f of the tolerance (1 %% + 0.02 N m)\n" % o["curve_worst"])
        for j in o["joints"]:
            if j["type"] == "revolute":
                w("  %s hard limits %.4f .. %.4f rad (%.1f .. %.1f deg)\n" % (
                    j["name"], j["limit"][0], j["limit"][1], math.degrees(j["limit"][0]), math.degrees(j["limit"][1])))
        w("  %s\n" % notes.get(o["name"], ""))
    return out.getvalue()


def tables(occs, geo, nk):
    out = io.StringIO()
    w = out.write
    for o in occs:
        w("\n**occupant_%s** (%s, %g kg, %g m): segments (COM in the link frame; inertia about the COM in link"
          " axes; products other than ixy are 0)\n\n" % (o["name"], o["sex"], o["M"], o["H"]))
        w("| link | mass [kg] | % M | COM [m] | Ixx Iyy Izz [kg m^2] | Ixy | source |\n|---|---|---|---|---|---|---|\n")
        order = ["pelvis", "trunk"] + ["%s_r" % s for s in ("upper_arm", "forearm", "thigh", "shank", "foot")]
        for k in order:
            sg = o["segs"][k]
            I = sg["I"]
            w("| %s | %s | %.3f | %s | %s %s %s | %s | %s |\n" % (
                k if k in ("pelvis", "trunk") else k[:-2] + "_r/_l", g6(sg["mass"]), 100 * sg["mass"] / o["M"],
                pos(sg["com"]), g6(I[0][0]), g6(I[1][1]), g6(I[2][2]), g6(I[0][1]), sg["src"]))
        nm = nk["model"]
        for l_ in NECK_LINKS:
            I = nm["links"][l_]["inertia"]
            k = o["k_neck"]
            w("| %s | %s | %.3f | %s | %s %s %s | 0 | neck_m50%s |\n" % (
                l_, g6(o["neck_masses"][l_]), 100 * o["neck_masses"][l_] / o["M"], pos(nm["links"][l_]["com"]),
                g6(k * I[0]), g6(k * I[1]), g6(k * I[2]), "" if k == 1.0 else " x %.5f" % k))
        w("\nJoint origins (in the parent link frame) and layout:\n\n| joint | parent -> child | type | origin [m] |\n|---|---|---|---|\n")
        for j in o["joints"]:
            if j["name"].endswith("_l"):
                continue
            w("| %s | %s -> %s | %s | %s |\n" % (j["name"].replace("_r", "_r/_l"), j["parent"], j["child"],
                                                j["type"], pos(j["origin"], 5)))
        w("\nContact surfaces (right side; left mirrored in z):\n\n| surface | link | shape | size [m] | centre [m] |\n|---|---|---|---|---|\n")
        for g in o["geoms"]:
            if g["name"].endswith("_l"):
                continue
            size = ("r %.4f" % g["r"]) if g["type"] == "sphere" else (
                "r %.4f, cylinder %.4f (%s)" % (g["r"], g["len"], g["axis"]) if g["type"] == "capsule"
                else "%s" % pos(g["size"]))
            w("| %s | %s | %s | %s | %s |\n" % (g["name"], g["link"], g["type"], size, pos(g["xyz"])))
        w("\nPoints: %s\n" % "; ".join("%s on %s at %s" % (n, l_, pos(p)) for n, l_, p in o["points"]))
    o = occs[0]
    w("\nPassive laws (male; the female's are identical): Tau(q) = A exp(a (q - hi)) + B exp(b (q - lo)),"
      " M = -Tau, in occusim's coordinates; M'(0) the stiffness at zero, M'(lo), M'(hi) at the range ends:\n\n"
      "| joint axis | A [N m] | a [1/rad] | hi [rad] | B [N m] | b [1/rad] | lo [rad] | M(0) [N m] | M'(lo) M'(0) M'(hi) [N m/rad]"
      " | curve q range [rad] | points | source |\n|---|---|---|---|---|---|---|---|---|---|---|---|\n")
    for j in o["joints"]:
        if j["name"].endswith("_l"):
            continue    # left: x and y laws mirrored (lo, hi -> -hi, -lo), z and hinges equal
        for ax, law in sorted(j.get("laws", {}).items()):
            pts = law["points"]
            w("| %s %s | %s | %s | %s | %s | %s | %s | %s | %.3g %.3g %.3g | %.4f .. %.4f | %d | %s |\n" % (
                j["name"], ax or "q", g6(law["A"]), g6(law["a"]), g6(law["hi"]), g6(law["B"]), g6(law["b"]),
                g6(law["lo"]), g6(float("%.3g" % law_moment(law, 0.0))), law_slope(law, law["lo"]), law_slope(law, 0.0),
                law_slope(law, law["hi"]), pts[0][0], pts[-1][0], len(pts), law["src"]))
    return out.getvalue()


# ---------------------------------------------------------------------------------------------
def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--check", action="store_true", help="compare with the existing files (exit 1 if different)")
    ap.add_argument("--tables", action="store_true", help="print markdown tables for docs/models.md")
    args = ap.parse_args(argv)
    prog = "gen_occupant_urdf.py"
    try:
        occs, geo, nk = build_all(DATA)
        outputs = {}
        checks = []
        for o in occs:
            text = urdf_text(o, nk, DATA)
            checks.append(validate(text, o, nk))
            outputs[os.path.join(MODELS, "occupant_%s.urdf" % o["name"])] = text
        ptexts = {}
        for pname, desc, spec in POSTURES:
            ptexts[os.path.join(POSTURE_DIR, pname + ".yaml")] = posture_text(pname, desc, spec)
        validate_postures(ptexts, checks)
        for o in occs:
            if abs(o["com_height"] - o["deleva_com_height"]) > COM_TOL_DELEVA:
                fail("occupant_%s: standing COM %.4f m, de Leva %.4f m: more than %g m apart"
                     % (o["name"], o["com_height"], o["deleva_com_height"], COM_TOL_DELEVA))
        outputs.update(ptexts)
        notes = {}
        for o in occs:  # the occusim reader on the generated text (temporary file)
            with tempfile.TemporaryDirectory() as tmp:
                p = os.path.join(tmp, "occupant_%s.urdf" % o["name"])
                with open(p, "w", encoding="utf-8", newline="\n") as fh:
                    fh.write(outputs[os.path.join(MODELS, "occupant_%s.urdf" % o["name"])])
                notes[o["name"]] = run_reader(p)
    except ValidationError as e:
        print("%s: VALIDATION FAILED: %s" % (prog, e), file=sys.stderr)
        return 2
    except neck.ValidationError as e:
        print("%s: VALIDATION FAILED: neck model: %s" % (prog, e), file=sys.stderr)
        return 2
    except (OSError, KeyError) as e:
        print("%s: VALIDATION FAILED: cannot read the input data: %r" % (prog, e), file=sys.stderr)
        return 2

    if args.tables:
        sys.stdout.write(tables(occs, geo, nk))
        sys.stdout.write("\n" + report(occs, geo, nk, notes))
        return 0
    if args.check:
        status = 0
        for path, text in outputs.items():
            rel = os.path.relpath(path, ROOT)
            try:
                with open(path, "r", encoding="utf-8", newline="") as fh:
                    old = fh.read()
            except OSError as e:
                print("%s: %s cannot be read (%s); regenerate with tools/gen_occupant_urdf.py"
                      % (prog, rel, e.strerror), file=sys.stderr)
                status = 1
                continue
            if old != text:
                diff = list(difflib.unified_diff(old.splitlines(), text.splitlines(), rel, "regenerated",
                                                 lineterm="", n=1))
                print("%s: %s differs from what the generator produces (%d diff lines); do not edit it by"
                      " hand, regenerate with python3 tools/gen_occupant_urdf.py" % (prog, rel, len(diff)),
                      file=sys.stderr)
                for line in diff[:40]:
                    print("  " + line, file=sys.stderr)
                status = 1
        if status == 0:
            print("%s: %d files up to date" % (prog, len(outputs)))
        return status
    os.makedirs(POSTURE_DIR, exist_ok=True)
    for path, text in outputs.items():
        with open(path, "w", encoding="utf-8", newline="\n") as fh:
            fh.write(text)
        print("%s: wrote %s" % (prog, os.path.relpath(path, ROOT)))
    sys.stdout.write(report(occs, geo, nk, notes))
    return 0


if __name__ == "__main__":
    sys.exit(main())
