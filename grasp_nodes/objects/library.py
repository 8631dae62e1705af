"""Procedural, part-labelled objects for the 14 vocabulary categories.

Every generator samples real-world dimensions (metres) from its own seeded generator,
builds the parts as manifold3d solids (hollow vessels really hollow: open top, wall
thickness), unions them into one watertight mesh with per-triangle part labels, and
returns an ObjectInstance resting upright on z=0 with the origin at its footprint centre.
"""
from __future__ import annotations

import math
import zlib

import numpy as np

from ..vocabulary import load_vocabulary
from .builder import (Assembly, affine, arc_tube, box, compose, cylinder, extrude,
                      hollow_vessel, hull, revolve, rot_x, rot_y, rot_z, segments_for)
from .instance import ObjectInstance

# Densities (kg/m^3) of plausible materials; closed shells that stand for hollow
# appliances (kettle, bottle, keyboard, laptop) use an effective density.
CERAMIC, ALUMINIUM, STEEL, PLASTIC, NYLON, WOOD = 2300.0, 2700.0, 7850.0, 1050.0, 1150.0, 650.0
HANDLE_PLASTIC = 1300.0   # cellulose acetate (screwdriver handles)
KEYBOARD_FOOT = 0.002     # m, rubber pads under a keyboard's front edge (not sourced)

# Real-world ranges of the sampled dimensions (metres); the tests check the built meshes
# against the derived EXTENT_RANGES.
PARAM_RANGES: dict[str, dict[str, tuple[float, float]]] = {
    "mug": dict(radius=(0.037, 0.045), height=(0.09, 0.11), wall=(0.003, 0.005),
                floor=(0.005, 0.008), handle_radius=(0.024, 0.032), handle_tube=(0.005, 0.007)),
    # pan and pot: stamped aluminium (walls 1.8-3 mm, bases 3-4 mm); sources in docs/judge.md
    "pan": dict(radius_top=(0.11, 0.14), flare=(0.01, 0.02), height=(0.04, 0.06),
                wall=(0.0018, 0.003), floor=(0.003, 0.004), handle_length=(0.16, 0.22),
                handle_width=(0.024, 0.03), handle_thickness=(0.012, 0.018),
                handle_elevation_deg=(5.0, 12.0)),
    "pot": dict(radius=(0.11, 0.14), height=(0.12, 0.17), wall=(0.0018, 0.003),
                floor=(0.003, 0.004), handle_radius=(0.025, 0.035), handle_tube=(0.006, 0.008),
                lid_thickness=(0.0018, 0.0025)),
    "kettle": dict(radius=(0.075, 0.09), height=(0.16, 0.22), top_ratio=(0.6, 0.75),
                   handle_radius=(0.045, 0.06), handle_tube=(0.009, 0.012),
                   spout_length=(0.08, 0.11), spout_elevation_deg=(35.0, 50.0)),
    "knife": dict(blade_length=(0.12, 0.20), blade_height=(0.025, 0.045),
                  blade_thickness=(0.0015, 0.0025), handle_length=(0.10, 0.13),
                  handle_width=(0.018, 0.024), handle_thickness=(0.014, 0.02)),
    "spatula": dict(head_length=(0.08, 0.11), head_width=(0.06, 0.08),
                    head_thickness=(0.002, 0.004), handle_length=(0.18, 0.24),
                    handle_width=(0.018, 0.024), handle_thickness=(0.010, 0.014)),
    "hammer": dict(handle_length=(0.25, 0.33), handle_radius=(0.012, 0.016),
                   head_length=(0.10, 0.13), head_width=(0.024, 0.03),
                   head_height=(0.024, 0.03)),
    "bottle": dict(radius=(0.032, 0.04), height=(0.18, 0.25), neck_radius=(0.013, 0.016),
                   shoulder=(0.03, 0.05), neck_height=(0.02, 0.03), cap_height=(0.015, 0.022)),
    "bowl": dict(radius_top=(0.07, 0.09), radius_bottom=(0.035, 0.05), height=(0.06, 0.085),
                 wall=(0.004, 0.006), floor=(0.005, 0.007), rim_height=(0.008, 0.012),
                 lip=(0.002, 0.004)),
    "basin": dict(radius_top=(0.175, 0.225), taper=(0.03, 0.06), height=(0.12, 0.18),
                  wall=(0.004, 0.006), floor=(0.005, 0.007), rim_height=(0.012, 0.018),
                  lip=(0.008, 0.015)),
    # keyboard: on its feet, back edge raised by the tilt legs (ISO 9241-410: 0-15 degrees)
    "keyboard": dict(length=(0.42, 0.46), depth=(0.12, 0.15), base_height=(0.010, 0.015),
                     key_height=(0.006, 0.009), tilt_deg=(5.0, 10.0)),
    "laptop": dict(width=(0.30, 0.34), depth=(0.21, 0.24), base_height=(0.015, 0.02),
                   screen_height=(0.19, 0.22), screen_thickness=(0.005, 0.007),
                   open_angle_deg=(100.0, 115.0)),
    "tray": dict(length=(0.35, 0.45), width=(0.25, 0.32), height=(0.02, 0.04),
                 wall=(0.006, 0.01), floor=(0.006, 0.008), handle_length=(0.10, 0.14),
                 handle_standoff=(0.025, 0.035), handle_thickness=(0.014, 0.018)),
    "screwdriver": dict(handle_length=(0.09, 0.12), handle_radius=(0.012, 0.016),
                        shaft_length=(0.08, 0.15), shaft_radius=(0.0025, 0.004)),
}


def _sample(rng: np.random.Generator, category: str) -> dict:
    return {k: float(rng.uniform(lo, hi)) for k, (lo, hi) in PARAM_RANGES[category].items()}


# --- vessels ------------------------------------------------------------------------------
def _mug(p, a: Assembly):
    ro, h, t, tb = p["radius"], p["height"], p["wall"], p["floor"]
    n = 20
    body, cutter, ri_fn = hollow_vessel(lambda z: ro, h, t, tb, n)
    a.add(body, "body", CERAMIC)
    R, rt = p["handle_radius"], p["handle_tube"]
    R = min(R, 0.5 * h - rt - 0.008)
    p["handle_radius"] = R
    zc = 0.52 * h
    delta = 15.0
    # arc in the xz plane on the +x side, its ends inside the wall
    tube = arc_tube(R, rt, -90.0 - delta, 180.0 + 2 * delta, n=10)
    tube = tube.transform(compose(affine(None, (ro, 0.0, zc)), affine(rot_x(90.0))))
    tube = tube.cut(cutter).clip_pieces((1.0, 0.0, 0.0), ri_fn(zc))
    a.add(tube, "handle", CERAMIC)


def _pan(p, a: Assembly, make_handle=None):
    """`make_handle(L, w, th, A) -> Prim`: another handle shape along +x of the attachment
    frame A (variety.py); default the flat bar."""
    rt, h, t, tb = p["radius_top"], p["height"], p["wall"], p["floor"]
    rb = rt - p["flare"]
    n = segments_for(rt, 24, 32)
    ro_fn = lambda z: rb + (rt - rb) * z / h  # noqa: E731
    body, cutter, ri_fn = hollow_vessel(ro_fn, h, t, tb, n)
    a.add(body, "body", ALUMINIUM)
    L, w, th = p["handle_length"], p["handle_width"], p["handle_thickness"]
    el = p["handle_elevation_deg"]
    za = h - 0.5 * th - 0.004
    x0 = ro_fn(za) - 0.6 * t
    # box from x0 along +x tilted up by `el` about the attachment point
    A = compose(affine(None, (x0, 0.0, za)), affine(rot_y(-el)))
    if make_handle is None:
        hb = box((L, w, th), (0.5 * L, 0.0, 0.0)).transform(A)
    else:
        hb = make_handle(L, w, th, A)
    hb = hb.cut(cutter).clip_pieces((1.0, 0.0, 0.0), ri_fn(za + 0.5 * th) + 0.3 * t)
    a.add(hb, "handle", PLASTIC)


def _pot(p, a: Assembly):
    ro, h, t, tb = p["radius"], p["height"], p["wall"], p["floor"]
    n = segments_for(ro, 24, 32)
    body, cutter, ri_fn = hollow_vessel(lambda z: ro, h, t, tb, n)
    a.add(body, "body", ALUMINIUM)
    R, rt = p["handle_radius"], p["handle_tube"]
    zh = h - rt - 0.012
    delta = 15.0
    for inst, yaw in ((0, 0.0), (1, 180.0)):
        tube = arc_tube(R, rt, -90.0 - delta, 180.0 + 2 * delta, n=10)
        tube = tube.transform(affine(None, (ro, 0.0, zh)))
        tube = tube.cut(cutter).clip_pieces((1.0, 0.0, 0.0), ri_fn(zh))
        a.add(tube.transform(affine(rot_z(yaw))), "handle", ALUMINIUM, instance=inst)
    # lid: a disc resting on (overlapping) the rim, plus a knob
    tl = p["lid_thickness"]
    rl = ro + 0.004
    z0, z1 = h - 0.0015, h + tl
    rk, hk = 0.014, 0.018
    disc = np.array([(0.0, z0), (rl, z0), (rl, z1), (0.0, z1)])
    knob = np.array([(0.0, z1 - 0.001), (0.6 * rk, z1 - 0.001), (rk, z1 + hk), (0.0, z1 + hk)])
    prof = [(0.0, z0), (rl, z0), (rl, z1), (0.6 * rk, z1), (rk, z1 + hk), (0.0, z1 + hk)]
    a.add(revolve(np.array(prof), [disc, knob], n), "lid", ALUMINIUM)
    p["lid_knob_height"] = hk


def _bowl(p, a: Assembly, rim_density=CERAMIC, K=3, lo=16, hi=24):
    rt, rb, h, t, tb = p["radius_top"], p["radius_bottom"], p["height"], p["wall"], p["floor"]
    rh, lip = p["rim_height"], p["lip"]
    hbody = h - rh
    n = segments_for(rt, lo, hi)
    if "taper" in p:      # basin: straight frustum wall
        ro_fn = lambda z: rb + (rt - rb) * z / h  # noqa: E731
    else:                 # bowl: quadratic flare, steep near the rim
        ro_fn = lambda z: rb + (rt - rb) * (1.0 - (1.0 - z / h) ** 2)  # noqa: E731
    body, _, ri_fn = hollow_vessel(ro_fn, hbody + 0.001, t, tb, n, K=K)
    a.add(body, "body", rim_density)
    ro_r, ri_r = ro_fn(hbody), ri_fn(hbody)
    z0 = hbody
    q = np.array([(ri_r - 0.3 * lip, z0), (ro_r + lip, z0), (ro_r + lip, h - 0.3 * lip - 0.001),
                  (ro_r + 0.6 * lip, h), (ri_r, h)])
    a.add(revolve(q, [q], n), "rim", rim_density)
    p["rim_outer_radius"] = ro_r + lip


def _basin(p, a: Assembly):
    p["radius_bottom"] = p["radius_top"] - p["taper"]
    _bowl(p, a, rim_density=950.0, K=1, lo=32, hi=40)


# --- appliances ---------------------------------------------------------------------------
def _kettle(p, a: Assembly):
    rb, h = p["radius"], p["height"]
    rtop = rb * p["top_ratio"]
    zs = 0.15 * h
    n = 24
    prof = np.array([(0.0, 0.0), (rb, 0.0), (rb, zs), (rtop, h), (0.0, h)])
    a.add(revolve(prof, [prof], n), "body", 300.0)
    r_fn = lambda z: rb if z <= zs else rb + (rtop - rb) * (z - zs) / (h - zs)  # noqa: E731
    # lid + knob
    rl = 0.85 * rtop
    lid = np.array([(0.0, h - 0.003), (rl, h - 0.003), (rl, h + 0.008), (0.0, h + 0.008)])
    knob = np.array([(0.0, h + 0.007), (0.012, h + 0.007), (0.016, h + 0.025), (0.0, h + 0.025)])
    prof = [(0.0, h - 0.003), (rl, h - 0.003), (rl, h + 0.008), (0.012, h + 0.008),
            (0.016, h + 0.025), (0.0, h + 0.025)]
    a.add(revolve(np.array(prof), [lid, knob], n), "lid", PLASTIC)
    # handle: a D arc in the xz plane on the -x side
    R, rt = p["handle_radius"], p["handle_tube"]
    R = min(R, 0.5 * (h - zs) - rt - 0.005)
    p["handle_radius"] = R
    zc = zs + 0.5 * (h - zs) + 0.01
    delta = 30.0
    tube = arc_tube(R, rt, -90.0 - delta, 180.0 + 2 * delta, n=10)
    tube = tube.transform(compose(affine(None, (-r_fn(zc), 0.0, zc)),
                                  compose(affine(rot_z(180.0)), affine(rot_x(90.0)))))
    tube = tube.clip_pieces((-1.0, 0.0, 0.0), r_fn(zc) - R * math.sin(math.radians(delta)))
    a.add(tube, "handle", PLASTIC)
    # spout: frustum from inside the body, tilted up towards +x
    L, el = p["spout_length"], p["spout_elevation_deg"]
    z0 = 0.3 * h
    x0 = r_fn(z0) - 0.03
    sp = cylinder(L + 0.03, 0.017, 0.008, 12,
                  compose(affine(None, (x0, 0.0, z0)), affine(rot_y(90.0 - el))))
    a.add(sp, "spout", PLASTIC)


def _bottle(p, a: Assembly):
    R, h, rn = p["radius"], p["height"], p["neck_radius"]
    hs, hn, hc = p["shoulder"], p["neck_height"], p["cap_height"]
    zb = h - hc + 0.006 - hn - hs     # top of the straight body
    zn = zb + hs
    ztop = zn + hn
    n = 24
    ang = np.linspace(0, 0.5 * np.pi, 5)
    shoulder = [(rn + (R - rn) * math.cos(t), zb + hs * math.sin(t)) for t in ang]
    prof = np.array([(0.0, 0.0), (R, 0.0)] + shoulder[:-1] + [(rn, zn), (rn, ztop), (0.0, ztop)])
    lower = np.array([(0.0, 0.0), (R, 0.0)] + shoulder[:-1] + [(rn, zn), (0.0, zn)])
    neck = np.array([(0.0, zn), (rn, zn), (rn, ztop), (0.0, ztop)])
    a.add(revolve(prof, [lower, neck], n), "body", 400.0)
    rc = rn + p.get("cap_clearance", 0.0025)      # (variety.py widens the cap and tapers it)
    cap = cylinder(hc, rc, rc * p.get("cap_taper", 1.0), 20, affine(None, (0.0, 0.0, ztop - 0.006)))
    a.add(cap, "cap", PLASTIC)
    p["total_height"] = ztop - 0.006 + hc


# --- tools (lying flat, long axis along x) ---------------------------------------------------
def _knife(p, a: Assembly):
    Lb, hb, tb = p["blade_length"], p["blade_height"], p["blade_thickness"]
    Lh, wh, th = p["handle_length"], p["handle_width"], p["handle_thickness"]
    a.add(box((Lh, wh, th), (-0.5 * Lh + 0.004, 0.0, 0.5 * th)), "handle", PLASTIC)
    spine = 0.5 * wh - 0.002
    edge = spine - hb
    poly = np.array([(0.0, edge), (0.55 * Lb, edge), (0.85 * Lb, edge + 0.35 * hb),
                     (Lb, spine - 0.002), (Lb - 0.004, spine), (0.0, spine)])
    a.add(extrude(poly, 0.0006, 0.0006 + tb), "blade", STEEL)


def _spatula(p, a: Assembly):
    Lh, wh, th = p["head_length"], p["head_width"], p["head_thickness"]
    L, w, t = p["handle_length"], p["handle_width"], p["handle_thickness"]
    poly = np.array([(0.0, -0.3 * wh), (Lh - 0.01, -0.5 * wh), (Lh, -0.5 * wh + 0.01),
                     (Lh, 0.5 * wh - 0.01), (Lh - 0.01, 0.5 * wh), (0.0, 0.3 * wh)])
    a.add(extrude(poly, 0.0, th), "head", NYLON)
    a.add(box((L, w, t), (-0.5 * L + 0.01, 0.0, 0.0006 + 0.5 * t)), "handle", NYLON)


def _hammer(p, a: Assembly):
    L, r = p["handle_length"], p["handle_radius"]
    Hl, Hw, Hh = p["head_length"], p["head_width"], p["head_height"]
    Hh = max(Hh, 1.6 * r + 0.004)
    p["head_height"] = Hh
    rz = 0.8 * r                         # oval section, flatter vertically
    zc = 0.0006 + rz
    A = compose(affine(None, (0.0, 0.0, zc)), compose(affine(np.diag([1.0, 1.0, rz / r])),
                                                       affine(rot_y(90.0))))
    a.add(cylinder(L, r, r, 16, A), "handle", WOOD)
    a.add(box((Hw, Hl, Hh), (L - 0.5 * Hw + 0.004, 0.0, 0.5 * Hh)), "head", STEEL)


def _screwdriver(p, a: Assembly):
    Lh, rh = p["handle_length"], p["handle_radius"]
    Ls, rs = p["shaft_length"], p["shaft_radius"]
    # keep the com over the handle (it rests on the handle's flat): moment balance about
    # the handle's front face with a 1.3 safety factor, shortening the shaft (then thinning)
    area = 2.0 * math.sqrt(2.0) * rh * rh
    budget = HANDLE_PLASTIC * area * Lh * Lh / (1.3 * STEEL * math.pi)   # >= rs^2 Ls^2
    Ls = min(Ls, math.sqrt(budget) / rs)
    if Ls < 0.08:
        Ls = 0.08
        rs = math.sqrt(budget) / Ls
    p["shaft_length"], p["shaft_radius"] = Ls, rs
    zc = rh * math.cos(math.pi / 8)      # octagon with a flat face down
    A = compose(affine(None, (-Lh, 0.0, zc)), compose(affine(rot_x(22.5)), affine(rot_y(90.0))))
    a.add(cylinder(Lh, rh, rh, 8, A), "handle", HANDLE_PLASTIC)
    A = compose(affine(None, (-0.012, 0.0, zc)), affine(rot_y(90.0)))
    shaft = cylinder(Ls + 0.012 - 0.008, rs, rs, 16, A)
    tip = cylinder(0.0085, rs, 0.45 * rs, 16,
                   compose(affine(None, (Ls - 0.0085, 0.0, zc)), affine(rot_y(90.0))))
    a.add(shaft + tip, "shaft", STEEL)


# --- flat appliances ----------------------------------------------------------------------
def _keyboard(p, a: Assembly):
    """A keyboard standing on its feet: rubber pads under the front edge (-y), tilt legs
    under the back edge (+y), so the case slopes up by ``tilt_deg`` and the back edge stands
    clear of the table (the gap a jaw's lower finger enters)."""
    L, D, Hb, hk = p["length"], p["depth"], p["base_height"], p["key_height"]
    th = p["tilt_deg"]
    foot = KEYBOARD_FOOT
    parts = [box((L, D, Hb), (0.0, 0.0, 0.5 * Hb))]
    pitch, key, margin = 0.019, 0.0155, 0.012
    rows = 6
    pitch_y = min(pitch, (D - 2 * margin) / rows)
    ncol = int((L - 2 * margin) // pitch)
    x0 = -0.5 * (ncol - 1) * pitch
    y0 = -0.5 * (rows - 1) * pitch_y
    keys = None
    for r in range(rows):
        y = y0 + r * pitch_y
        row = None
        if r == 0:   # space bar row: a wide bar in the middle, keys at the sides
            spans = [(-0.5 * ncol * pitch + margin * 0, -0.22 * ncol * pitch),
                     (-0.2 * ncol * pitch, 0.2 * ncol * pitch),
                     (0.22 * ncol * pitch, 0.5 * ncol * pitch)]
            cells = [((s0 + s1) / 2, s1 - s0 - (pitch - key)) for s0, s1 in spans]
        else:
            cells = [(x0 + c * pitch, key) for c in range(ncol)]
        for cx, wx in cells:
            hz = hk + 0.001            # keys sink 1 mm into the base
            k = box((wx, key * (pitch_y / pitch), hz), (cx, y, Hb + 0.5 * hz - 0.001))
            row = k if row is None else row + k
        # one convex piece per row (the row's hull) for physics
        row_pts = np.concatenate(row.pieces)
        row = type(row)(row.solid, [row_pts])
        keys = row if keys is None else keys + row
    # tilt about the front-bottom edge (y = -D/2, z = 0), then lift onto the front pads
    tilt = compose(affine(None, (0.0, -0.5 * D, foot)),
                   compose(affine(rot_x(th)), affine(None, (0.0, 0.5 * D, 0.0))))
    case = parts[0].transform(tilt)
    sin_t, cos_t = math.sin(math.radians(th)), math.cos(math.radians(th))
    for sx in (-1.0, 1.0):
        xc = sx * (0.5 * L - 0.035)
        # front pad: from the table up 1 mm into the case's underside
        case = case + box((0.03, 0.012, foot + 0.001), (xc, -0.5 * D + 0.008, 0.5 * (foot + 0.001)))
        # tilt leg near the back edge: from the table up into the case's underside
        yl = 0.5 * D - 0.012
        zl = foot + (yl + 0.5 * D) * sin_t / cos_t * cos_t + 0.001
        case = case + box((0.02, 0.012, zl), (xc, yl - 0.004, 0.5 * zl))
    a.add(case, "base", 550.0)
    a.add(keys.transform(tilt), "keys", 550.0)
    p["key_columns"] = ncol
    p["back_gap"] = foot + D * sin_t      # clearance under the back edge, m


def _laptop(p, a: Assembly):
    W, D, Hb = p["width"], p["depth"], p["base_height"]
    Hs, ts, th = p["screen_height"], p["screen_thickness"], p["open_angle_deg"]
    a.add(box((D, W, Hb), (0.0, 0.0, 0.5 * Hb)), "base", 1000.0)
    phi = math.radians(th - 90.0)
    u = np.array([-math.sin(phi), 0.0, math.cos(phi)])     # up the screen
    nrm = np.array([math.cos(phi), 0.0, math.sin(phi)])    # display normal
    hinge = np.array([-0.5 * D + 0.002, 0.0, Hb])
    corners = [hinge + s * u - b * nrm + np.array([0.0, c, 0.0])
               for s in (-0.004, Hs) for b in (0.0, ts) for c in (-0.5 * W, 0.5 * W)]
    a.add(hull(corners), "screen", 1000.0)


def _tray(p, a: Assembly):
    L, W, H, t, tb = p["length"], p["width"], p["height"], p["wall"], p["floor"]
    from .builder import M, Prim
    outer = M.cube((L, W, H), True).translate((0.0, 0.0, 0.5 * H))
    inner = M.cube((L - 2 * t, W - 2 * t, H), True).translate((0.0, 0.0, tb + 0.5 * H))
    pieces = [box((L, W, tb), (0, 0, 0.5 * tb)).pieces[0]]
    hw = H - tb
    for sy in (-1, 1):
        pieces.append(box((L, t, hw), (0, sy * (0.5 * W - 0.5 * t), tb + 0.5 * hw)).pieces[0])
    for sx in (-1, 1):
        wall = box((t, W - 2 * t, hw), (sx * (0.5 * L - 0.5 * t), 0, tb + 0.5 * hw))
        pieces.append(wall.pieces[0])
    a.add(Prim(outer - inner, pieces), "base", WOOD)
    Lb, s, d = min(p["handle_length"], W - 0.06), p["handle_standoff"], p["handle_thickness"]
    p["handle_length"] = Lb
    zc = H - 0.001 - 0.5 * d
    aw = 0.012
    for inst, sx in ((0, 1.0), (1, -1.0)):
        bar = box((d, Lb, d), (0.5 * L + s, 0.0, zc))
        arm_len = s + 0.6 * t
        xa = 0.5 * L - 0.6 * t + 0.5 * arm_len
        h = bar
        for sy in (-1, 1):
            h = h + box((arm_len, aw, 0.8 * d), (xa, sy * (0.5 * Lb - 0.5 * aw - 0.002), zc))
        if sx < 0:
            h = h.transform(affine(rot_z(180.0)))
        a.add(h, "handle", WOOD, instance=inst)


_BUILDERS = {
    "mug": _mug, "pan": _pan, "pot": _pot, "kettle": _kettle, "knife": _knife,
    "spatula": _spatula, "hammer": _hammer, "bottle": _bottle, "bowl": _bowl,
    "basin": _basin, "keyboard": _keyboard, "laptop": _laptop, "tray": _tray,
    "screwdriver": _screwdriver,
}

CATEGORIES: tuple[str, ...] = tuple(c for c in load_vocabulary().category_names if c in _BUILDERS)


def make_object(category: str, seed: int = 0) -> ObjectInstance:
    """Build one random instance of `category` (a vocabulary category); deterministic in
    (category, seed). Raises ValueError naming the known categories on an unknown one."""
    if category not in _BUILDERS:
        raise ValueError(f"unknown object category {category!r}; known: {', '.join(CATEGORIES)}")
    vocab = load_vocabulary()
    if category not in vocab.categories:
        raise ValueError(f"category {category!r} is not in the vocabulary")
    part_names = vocab.categories[category].parts
    rng = np.random.default_rng([int(seed) & 0xFFFFFFFF, zlib.crc32(category.encode())])
    params = _sample(rng, category)
    asm = Assembly(part_names)
    _BUILDERS[category](params, asm)
    return finish(category, part_names, asm.build(), seed, params)


def finish(category, part_names, b: dict, seed, params) -> ObjectInstance:
    """Re-centre a built assembly: lowest point at z=0, footprint bbox centre at x=y=0."""
    V = b["vertices"]
    lo, hi = V.min(0), V.max(0)
    shift = -np.array([0.5 * (lo[0] + hi[0]), 0.5 * (lo[1] + hi[1]), lo[2]])
    params = dict(params)
    params["origin_shift"] = tuple(float(x) for x in shift)
    for part in part_names:
        if not np.any(b["face_part"] == part_names.index(part)):
            raise RuntimeError(f"{category}: part {part!r} has no faces")
    return ObjectInstance(
        category=category, part_names=tuple(part_names),
        vertices=V + shift, faces=b["faces"],
        face_part=b["face_part"], face_part_instance=b["face_part_instance"],
        convex_pieces=[p + shift for p in b["pieces"]],
        convex_piece_part=[int(x) for x in b["piece_part"]],
        convex_piece_instance=[int(x) for x in b["piece_instance"]],
        mass=float(b["mass"]), com=b["com"] + shift, inertia=b["inertia"],
        seed=seed, params=params)
