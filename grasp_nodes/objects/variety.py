"""Broadened shape families for training the perception: the library's category, more shapes.

``make_object(category, seed)`` (library.py) is the benchmark library: one shape family per
category, the dimensions real products have, physics-checked, and every benchmark's scenes are
built from it. ``make_varied_object(category, seed)`` draws, per instance, one of several
shape families of the same category and widens the library's dimension ranges (x0.85 at the
low end, x1.15 at the high end), so the part network meets the kinds of bodies and handles the
library never makes (issue #19): non-revolved bodies (oval bottles and rectangular basins,
octagonal kettles), other handle types and placements (square "D" loops, small ears, tall
loops, an arch over a kettle's top, pot lugs and upright loops, raised tray end boards with
or without a slot, round pan handles), tapered and barrel mugs, conical and lipless bowls,
long-necked and cylindrical bottles, claw and round hammer heads, table knives, compact
keyboards, and a secondary part that is not always darker than the first (``secondary_shade``
in ``params``, read by the renderer).

Used only to make grounding training data (``compose_scene(..., variety=True)``); no benchmark
scene uses it, so every procedural figure stays comparable with earlier runs. The families were
written from the categories' common product shapes, not from the real-mesh validation set.
Masses are from the same densities (the objects are never judged in physics). Deterministic in
(category, seed). Core module (no rclpy).
"""
from __future__ import annotations

import math
import zlib

import numpy as np

from ..vocabulary import load_vocabulary
from .builder import (Assembly, Prim, affine, arc_tube, box, compose, cylinder, extrude, hull,
                      hollow_vessel, revolve, rot_x, rot_y, rot_z, segments_for)
from .instance import ObjectInstance
from .library import (_BUILDERS, ALUMINIUM, CERAMIC, PARAM_RANGES, PLASTIC, STEEL, WOOD,
                      finish, make_object)

WIDEN_LO, WIDEN_HI = 0.85, 1.15

#: Shape families per category (the first is the library's own builder on widened ranges).
FAMILIES: dict[str, tuple[str, ...]] = {
    "mug": ("classic", "tapered", "barrel", "d_handle", "ear_handle", "tall_handle"),
    "pan": ("classic", "round_handle", "wide_handle"),
    "pot": ("classic", "lugs", "upright_loops"),
    "kettle": ("classic", "straight", "octagonal", "arch_handle"),
    "knife": ("classic", "table_knife"),
    "spatula": ("classic", "angled_head"),
    "hammer": ("classic", "claw", "round_head"),
    "bottle": ("classic", "oval", "long_neck", "cylinder", "wide_cap"),
    "bowl": ("classic", "conical", "lipless"),
    "basin": ("classic", "rectangular"),
    "keyboard": ("classic", "compact"),
    "laptop": ("classic",),
    "tray": ("classic", "end_boards", "slotted_boards"),
    "screwdriver": ("classic",),
}

# Ranges that replace the widened library range in a family (metres, degrees).
_OVERRIDES: dict[tuple[str, str], dict[str, tuple[float, float]]] = {
    ("mug", "ear_handle"): dict(handle_radius=(0.012, 0.018), handle_tube=(0.004, 0.006)),
    ("mug", "tall_handle"): dict(handle_tube=(0.004, 0.006)),
    ("pan", "classic"): dict(radius_top=(0.09, 0.15)),
    ("pot", "classic"): dict(height=(0.08, 0.20)),
    ("kettle", "straight"): dict(top_ratio=(0.85, 1.0)),
    ("knife", "table_knife"): dict(blade_height=(0.014, 0.024), blade_length=(0.10, 0.13),
                                   handle_width=(0.011, 0.018), handle_thickness=(0.004, 0.009)),
    ("bottle", "long_neck"): dict(height=(0.26, 0.33), neck_height=(0.05, 0.09),
                                  shoulder=(0.04, 0.07), neck_radius=(0.011, 0.015)),
    ("bottle", "cylinder"): dict(radius=(0.035, 0.05), height=(0.2, 0.3)),
    ("bowl", "classic"): dict(radius_top=(0.045, 0.10), height=(0.04, 0.09)),
    ("keyboard", "compact"): dict(length=(0.28, 0.36), depth=(0.10, 0.13), tilt_deg=(0.0, 6.0)),
    ("laptop", "classic"): dict(open_angle_deg=(90.0, 135.0), width=(0.28, 0.40),
                                depth=(0.19, 0.27)),
}


def _sample(rng: np.random.Generator, category: str, family: str) -> dict:
    out = {}
    over = _OVERRIDES.get((category, family), {})
    for k, (lo, hi) in PARAM_RANGES[category].items():
        lo2, hi2 = over.get(k, (lo * WIDEN_LO, hi * WIDEN_HI))
        out[k] = float(rng.uniform(lo2, hi2))
    return out


class _Transformed(Assembly):
    """An Assembly that applies one affine map to every part added (oval bodies)."""

    def __init__(self, part_names, A):
        super().__init__(part_names)
        self.A = A

    def add(self, prim: Prim, part: str, density: float, instance: int = 0) -> None:
        super().add(prim.transform(self.A), part, density, instance)


# --- mugs ---------------------------------------------------------------------------------
def _mug_v(p, a: Assembly, rng, family: str):
    ro, h, t, tb = p["radius"], p["height"], p["wall"], p["floor"]
    n = 20
    if family == "tapered":
        rb = ro * rng.uniform(0.72, 0.9)
        ro_fn, K = (lambda z: rb + (ro - rb) * z / h), 3
    elif family == "barrel":
        b = rng.uniform(0.05, 0.12)
        ro_fn, K = (lambda z: ro * (1.0 + b * math.sin(math.pi * z / h))), 4
    else:
        ro_fn, K = (lambda z: ro), 1
    body, cutter, ri_fn = hollow_vessel(ro_fn, h, t, tb, n, K=K)
    a.add(body, "body", CERAMIC)
    R, rt = p["handle_radius"], p["handle_tube"]
    zc = rng.uniform(0.42, 0.62) * h if family != "ear_handle" else rng.uniform(0.6, 0.72) * h
    sz = rng.uniform(1.3, 1.7) if family == "tall_handle" else 1.0
    R = min(R, (min(zc, h - zc) - rt - 0.006) / sz)
    if family == "d_handle":
        out = rng.uniform(0.022, 0.034)
        span = min(rng.uniform(0.045, 0.07), 2 * min(zc, h - zc) - 2 * rt - 0.01)
        x0 = min(ri_fn(zc - 0.5 * span), ri_fn(zc + 0.5 * span)) + 0.5 * t
        xa = max(ro_fn(zc - 0.5 * span), ro_fn(zc + 0.5 * span)) + out
        s = 2 * rt
        bars = box((xa - x0 + s, s, s), (0.5 * (x0 + xa), 0.0, zc + 0.5 * span))
        bars = bars + box((xa - x0 + s, s, s), (0.5 * (x0 + xa), 0.0, zc - 0.5 * span))
        bars = bars + box((s, s, span + s), (xa, 0.0, zc))
        a.add(bars.cut(cutter), "handle", CERAMIC)
        return
    delta = 25.0
    z_ends = (zc - R * sz * math.cos(math.radians(delta)), zc + R * sz * math.cos(math.radians(delta)))
    xc = max(ro_fn(zc), *(ro_fn(z) for z in z_ends))
    tube = arc_tube(R, rt, -90.0 - delta, 180.0 + 2 * delta, n=10)
    tube = tube.transform(compose(affine(None, (xc, 0.0, zc)),
                                  compose(affine(np.diag([1.0, 1.0, sz])), affine(rot_x(90.0)))))
    a.add(tube.cut(cutter), "handle", CERAMIC)


# --- pans and pots ------------------------------------------------------------------------
def _pan_v(p, a: Assembly, rng, family: str):
    def make_handle(L, w, th, A):
        if family == "round_handle":
            r = 0.5 * rng.uniform(0.018, 0.026)
            return cylinder(L, r, r * rng.uniform(1.0, 1.25), 12, compose(A, affine(rot_y(90.0))))
        w1 = w * rng.uniform(1.2, 1.6)  # wide_handle: a flat handle widening towards its end
        return hull([(0.0, sy * 0.5 * w, sz * 0.5 * th) for sy in (-1, 1) for sz in (-1, 1)]
                    + [(L, sy * 0.5 * w1, sz * 0.4 * th) for sy in (-1, 1) for sz in (-1, 1)]).transform(A)
    _BUILDERS["pan"](p, a, make_handle)


def _pot_v(p, a: Assembly, rng, family: str):
    ro, h, t, tb = p["radius"], p["height"], p["wall"], p["floor"]
    n = segments_for(ro, 24, 32)
    body, cutter, ri_fn = hollow_vessel(lambda z: ro, h, t, tb, n)
    a.add(body, "body", ALUMINIUM)
    for inst, yaw in ((0, 0.0), (1, 180.0)):
        if family == "lugs":
            out, wid, thk = rng.uniform(0.025, 0.045), rng.uniform(0.06, 0.10), rng.uniform(0.008, 0.014)
            zh = h - 0.5 * thk - rng.uniform(0.005, 0.02)
            x0 = ri_fn(zh) + 0.5 * t
            hnd = hull([(x0, sy * 0.5 * wid, zh + sz * 0.5 * thk) for sy in (-1, 1) for sz in (-1, 1)]
                       + [(ro + out, sy * 0.35 * wid, zh + sz * 0.5 * thk) for sy in (-1, 1) for sz in (-1, 1)])
        else:   # upright loops: a mug-like loop in the vertical plane, near the top
            R, rt = 0.7 * p["handle_radius"], p["handle_tube"]
            zh = h - R - rt - 0.004
            tube = arc_tube(R, rt, -115.0, 230.0, n=10)
            hnd = tube.transform(compose(affine(None, (ro, 0.0, zh)), affine(rot_x(90.0))))
        a.add(hnd.cut(cutter).transform(affine(rot_z(yaw))), "handle", ALUMINIUM, instance=inst)
    tl = p["lid_thickness"]
    rl = ro + 0.004
    z0, z1 = h - 0.0015, h + tl
    rk, hk = rng.uniform(0.01, 0.02), rng.uniform(0.012, 0.025)
    disc = np.array([(0.0, z0), (rl, z0), (rl, z1), (0.0, z1)])
    knob = np.array([(0.0, z1 - 0.001), (0.6 * rk, z1 - 0.001), (rk, z1 + hk), (0.0, z1 + hk)])
    prof = [(0.0, z0), (rl, z0), (rl, z1), (0.6 * rk, z1), (rk, z1 + hk), (0.0, z1 + hk)]
    a.add(revolve(np.array(prof), [disc, knob], n), "lid", ALUMINIUM)


# --- kettles ------------------------------------------------------------------------------
def _kettle_v(p, a: Assembly, rng, family: str):
    rb, h = p["radius"], p["height"]
    rtop = rb * p["top_ratio"]
    zs = 0.15 * h
    if family == "octagonal":          # stove-top pot: a waist, eight flat sides
        n, rw, zw = 8, rb * rng.uniform(0.65, 0.8), rng.uniform(0.4, 0.55) * h
        rtop = rb * rng.uniform(0.85, 1.0)
        prof = np.array([(0.0, 0.0), (rb, 0.0), (rw, zw), (rtop, h), (0.0, h)])
        parts = [np.array([(0.0, 0.0), (rb, 0.0), (rw, zw), (0.0, zw)]),
                 np.array([(0.0, zw), (rw, zw), (rtop, h), (0.0, h)])]
        r_fn = lambda z: rb + (rw - rb) * z / zw if z <= zw else rw + (rtop - rw) * (z - zw) / (h - zw)  # noqa: E731
        a.add(revolve(prof, parts, n), "body", 300.0)
    else:
        n = 24
        prof = np.array([(0.0, 0.0), (rb, 0.0), (rb, zs), (rtop, h), (0.0, h)])
        a.add(revolve(prof, [prof], n), "body", 300.0)
        r_fn = lambda z: rb if z <= zs else rb + (rtop - rb) * (z - zs) / (h - zs)  # noqa: E731
    rl = 0.85 * rtop if family != "arch_handle" else 0.45 * rtop
    kh = rng.uniform(0.015, 0.025)
    lid = np.array([(0.0, h - 0.003), (rl, h - 0.003), (rl, h + 0.008), (0.0, h + 0.008)])
    knob = np.array([(0.0, h + 0.007), (0.012, h + 0.007), (0.016, h + kh), (0.0, h + kh)])
    prof = [(0.0, h - 0.003), (rl, h - 0.003), (rl, h + 0.008), (0.012, h + 0.008),
            (0.016, h + kh), (0.0, h + kh)]
    a.add(revolve(np.array(prof), [lid, knob], n), "lid", PLASTIC)
    R, rt = p["handle_radius"], p["handle_tube"]
    if family == "arch_handle":        # a bail over the top, across the lid, ends in the top
        R = min(max(0.8 * rtop, rl + 0.02), rtop - rt - 0.002)
        tube = arc_tube(R, rt, 0.0, 180.0, n=12)
        tube = tube.transform(compose(affine(None, (0.0, 0.0, h - 0.004)),
                                      compose(affine(np.diag([1.0, 1.0, rng.uniform(0.9, 1.4)])),
                                              affine(rot_x(90.0)))))
        a.add(tube.transform(affine(rot_z(90.0))), "handle", PLASTIC)
    else:
        R = min(R, 0.5 * (h - zs) - rt - 0.005)
        zc = zs + 0.5 * (h - zs) + 0.01
        delta = 30.0
        tube = arc_tube(R, rt, -90.0 - delta, 180.0 + 2 * delta, n=10)
        zl, zh = zc - R * math.cos(math.radians(delta)), zc + R * math.cos(math.radians(delta))
        xc = max(r_fn(zc), r_fn(zl), r_fn(zh))
        tube = tube.transform(compose(affine(None, (-xc, 0.0, zc)),
                                      compose(affine(rot_z(180.0)), affine(rot_x(90.0)))))
        a.add(tube, "handle", PLASTIC)
    L, el = p["spout_length"], p["spout_elevation_deg"]
    z0 = rng.uniform(0.25, 0.5) * h
    x0 = r_fn(z0) - 0.03
    r0 = rng.uniform(0.012, 0.02)
    sp = cylinder(L + 0.03, r0, r0 * rng.uniform(0.35, 0.6), 12,
                  compose(affine(None, (x0, 0.0, z0)), affine(rot_y(90.0 - el))))
    a.add(sp, "spout", PLASTIC)


# --- bottles ------------------------------------------------------------------------------
def _bottle_v(p, a: Assembly, rng, family: str):
    if family == "cylinder":           # flask / thermos: the neck nearly as wide as the body
        p["neck_radius"] = p["radius"] * rng.uniform(0.7, 0.9)
        p["shoulder"], p["neck_height"] = 0.3 * p["shoulder"], 0.5 * p["neck_height"]
        p["cap_height"] = rng.uniform(0.03, 0.06)
    p["cap_clearance"] = rng.uniform(0.004, 0.012) if family == "wide_cap" else 0.0025
    p["cap_taper"] = rng.uniform(0.85, 1.0)
    _BUILDERS["bottle"](p, a)


# --- bowls and basins ---------------------------------------------------------------------
def _bowl_v(p, a: Assembly, rng, family: str):
    if family == "conical":
        p["taper"] = p["radius_top"] - p["radius_bottom"]
    if family == "lipless":
        p["lip"] = rng.uniform(0.0003, 0.001)
    _BUILDERS["bowl"](p, a)


def _basin_v(p, a: Assembly, rng, family: str):
    L = 2 * p["radius_top"]
    W = L * rng.uniform(0.6, 0.85)
    h, t, tb, tap = p["height"], p["wall"], p["floor"], p["taper"]
    rh, lip = p["rim_height"], p["lip"]
    hb = h - rh

    def slab(l, w, z0, z1, l1=None, w1=None):
        l1, w1 = (l if l1 is None else l1), (w if w1 is None else w1)
        return hull([(sx * 0.5 * l, sy * 0.5 * w, z0) for sx in (-1, 1) for sy in (-1, 1)]
                    + [(sx * 0.5 * l1, sy * 0.5 * w1, z1) for sx in (-1, 1) for sy in (-1, 1)])
    k = tap / h
    outer = slab(L - 2 * tap, W - 2 * tap, 0.0, hb + 0.001, L - 2 * tap + 2 * k * hb, W - 2 * tap + 2 * k * hb)
    inner = slab(L - 2 * tap - 2 * t, W - 2 * tap - 2 * t, tb, h + 0.05,
                 L - 2 * tap - 2 * t + 2 * k * (h + 0.05 - tb), W - 2 * tap - 2 * t + 2 * k * (h + 0.05 - tb))
    a.add(Prim(outer.solid - inner.solid, outer.pieces), "body", 950.0)
    lo, wo = L - 2 * tap + 2 * k * hb, W - 2 * tap + 2 * k * hb
    ring = slab(lo + 2 * lip, wo + 2 * lip, hb, h)
    a.add(Prim(ring.solid - inner.solid, ring.pieces), "rim", 950.0)


# --- tools --------------------------------------------------------------------------------
def _knife_v(p, a: Assembly, rng, family: str):
    Lb, hb, tb = p["blade_length"], p["blade_height"], p["blade_thickness"]
    Lh, wh, th = p["handle_length"], p["handle_width"], p["handle_thickness"]
    a.add(box((Lh, wh, th), (-0.5 * Lh + 0.004, 0.0, 0.5 * th)), "handle", STEEL)
    e, s = -0.5 * hb, 0.5 * hb          # a table knife: blade centred, rounded tip
    poly = np.array([(0.0, e), (0.8 * Lb, e), (Lb, e + 0.35 * hb), (Lb, s - 0.3 * hb),
                     (0.8 * Lb, s), (0.0, s)])
    a.add(extrude(poly, 0.0006, 0.0006 + max(tb, 0.002)), "blade", STEEL)


def _spatula_v(p, a: Assembly, rng, family: str):
    Lh, wh, th = p["head_length"], p["head_width"], p["head_thickness"]
    L, w, t = p["handle_length"], p["handle_width"], p["handle_thickness"]
    ang = rng.uniform(8.0, 20.0)       # the handle rises from the head at an angle
    poly = np.array([(0.0, -0.3 * wh), (Lh - 0.01, -0.5 * wh), (Lh, -0.5 * wh + 0.01),
                     (Lh, 0.5 * wh - 0.01), (Lh - 0.01, 0.5 * wh), (0.0, 0.3 * wh)])
    a.add(extrude(poly, 0.0, th), "head", 1150.0)
    hnd = box((L, w, t), (-0.5 * L + 0.01, 0.0, 0.5 * t))
    a.add(hnd.transform(compose(affine(None, (0.0, 0.0, 0.0006)), affine(rot_y(ang)))), "handle", 1150.0)


def _hammer_v(p, a: Assembly, rng, family: str):
    L, r = p["handle_length"], p["handle_radius"]
    Hl, Hw, Hh = p["head_length"], p["head_width"], p["head_height"]
    Hh = max(Hh, 1.6 * r + 0.004)
    rz = 0.8 * r
    zc = 0.0006 + rz
    A = compose(affine(None, (0.0, 0.0, zc)), compose(affine(np.diag([1.0, 1.0, rz / r])),
                                                       affine(rot_y(90.0))))
    a.add(cylinder(L, r, r * rng.uniform(1.0, 1.3), 16, A), "handle", WOOD)
    xh = L - 0.5 * Hw + 0.004
    if family == "round_head":          # a cylindrical double-faced head across the handle
        rh = 0.5 * max(Hw, Hh)
        head = cylinder(Hl, rh, rh, 16, compose(affine(None, (xh, -0.5 * Hl, rh)), affine(rot_x(-90.0))))
    else:                               # claw: the face on one side, two tapering prongs on the other
        head = box((Hw, 0.5 * Hl, Hh), (xh, 0.25 * Hl, 0.5 * Hh))
        head = head + hull([(xh + sx * 0.5 * Hw, 0.0, z) for sx in (-1, 1) for z in (0.0, Hh)]
                           + [(xh + sx * 0.3 * Hw, -0.6 * Hl, z) for sx in (-1, 1)
                              for z in (0.0, 0.5 * Hh)])
    a.add(head, "head", STEEL)


# --- tray ---------------------------------------------------------------------------------
def _tray_v(p, a: Assembly, rng, family: str):
    L, W, H, t, tb = p["length"], p["width"], p["height"], p["wall"], p["floor"]
    from .builder import M
    outer = M.cube((L, W, H), True).translate((0.0, 0.0, 0.5 * H))
    inner = M.cube((L - 2 * t, W - 2 * t, H), True).translate((0.0, 0.0, tb + 0.5 * H))
    a.add(Prim(outer - inner, [box((L, W, tb), (0, 0, 0.5 * tb)).pieces[0]]), "base", WOOD)
    e = rng.uniform(0.03, 0.07)          # the end boards rise above the side walls
    wb = W * rng.uniform(0.6, 1.0)
    for inst, sx in ((0, 1.0), (1, -1.0)):
        board = box((t, wb, e + 0.002), (sx * (0.5 * L - 0.5 * t), 0.0, H - 0.001 + 0.5 * e))
        if family == "slotted_boards":
            slot = box((3 * t, min(0.11, 0.6 * wb), 0.35 * e), (sx * (0.5 * L - 0.5 * t), 0.0, H + 0.55 * e))
            board = board.cut(slot.solid)
        a.add(board, "handle", WOOD, instance=inst)


_VARIANT_BUILDERS = {"mug": _mug_v, "pan": _pan_v, "pot": _pot_v, "kettle": _kettle_v,
                     "bottle": _bottle_v, "bowl": _bowl_v, "basin": _basin_v, "knife": _knife_v,
                     "spatula": _spatula_v, "hammer": _hammer_v, "tray": _tray_v}


def make_varied_object(category: str, seed: int = 0, family: str | None = None) -> ObjectInstance:
    """One instance of `category` from a randomly drawn (or the named) shape family, with the
    widened dimension ranges; deterministic in (category, seed, family). A draw whose solid
    cannot be built is redrawn (up to 8 times), then the library's own instance is returned."""
    if category not in FAMILIES:
        raise ValueError(f"unknown object category {category!r}; known: {', '.join(FAMILIES)}")
    if family is not None and family not in FAMILIES[category]:
        raise ValueError(f"unknown {category} family {family!r}; known: {', '.join(FAMILIES[category])}")
    part_names = load_vocabulary().categories[category].parts
    rng = np.random.default_rng([int(seed) & 0xFFFFFFFF, zlib.crc32(category.encode()), 7])
    for _ in range(8):
        fam = family or str(rng.choice(FAMILIES[category]))
        params = _sample(rng, category, fam)
        a: Assembly = Assembly(part_names)
        if category == "bottle" and fam == "oval":
            a = _Transformed(part_names, affine(np.diag([1.0, rng.uniform(0.55, 0.85), 1.0])))
        try:
            if fam == "classic" or category not in _VARIANT_BUILDERS:
                _BUILDERS[category](params, a)
            elif category == "bottle" and fam == "oval":
                _bottle_v(params, a, rng, "classic")
            else:
                _VARIANT_BUILDERS[category](params, a, rng, fam)
            obj = finish(category, part_names, a.build(), seed, params)
        except (ValueError, RuntimeError):
            continue
        obj.params["family"] = fam
        obj.params["secondary_shade"] = float(rng.choice([0.85, 1.0, rng.uniform(0.6, 1.2)]))
        return obj
    return make_object(category, seed)
