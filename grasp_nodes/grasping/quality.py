"""Grasp wrench space, force closure and the Ferrari-Canny epsilon quality.

Contact model: each finger contact is a soft point contact with Coulomb friction ``mu``
(linearised as an ``m``-sided pyramid, unit normal force per contact) plus torsional friction
about the normal, ``gamma = 2/3 * mu * a`` for a pressure patch of radius ``a`` (the measured
contact patch, at least ``min_patch_radius``: pads are compliant). Without torsion two point
contacts can never resist a torque about the line joining them, so a parallel-jaw grasp
would never be force-closed in 6D.

Wrenches are ``[f, tau / L]`` with torques about ``center`` (object COM) scaled by a
characteristic length ``L`` (object radius), so forces and torques are commensurate. The
grasp wrench space is the convex hull of the union of all contacts' generators (the L1 GWS of
Ferrari & Canny); epsilon is the radius of the largest origin-centred ball inside it,
0 when the origin is not strictly inside (no force closure).
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.optimize import linprog, nnls
from scipy.spatial import ConvexHull, QhullError

from .contacts import Contact, GraspContacts

__all__ = ["friction_cone_edges", "contact_wrenches", "epsilon_quality", "force_closure",
           "GraspQuality", "grasp_quality", "dual_grasp_quality", "contacts_to_arrays", "load_factor",
           "load_generators", "generators_load_factor", "load_upper_bound",
           "pinch_load_ratio", "SPIN_CAPACITY_NM", "COUPLE_CAPACITY_NM", "CAPACITY_AT_FMU"]

FC_EPS = 1e-6   # epsilon below this counts as no force closure (numerical zero)


def _cross(a, b):
    """a x b for (3,) or (...,3) arrays (faster than np.cross for small inputs)."""
    a = np.asarray(a)
    b = np.asarray(b)
    return np.stack([a[..., 1] * b[..., 2] - a[..., 2] * b[..., 1],
                     a[..., 2] * b[..., 0] - a[..., 0] * b[..., 2],
                     a[..., 0] * b[..., 1] - a[..., 1] * b[..., 0]], axis=-1)


def _tangents(n: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Two unit tangents of unit normals ``n`` ((3,) or (K,3)), each orthogonal to the other."""
    a = np.where((np.abs(n[..., :1]) < 0.9), np.array([1.0, 0, 0]), np.array([0, 1.0, 0]))
    t1 = _cross(n, a)
    t1 = t1 / np.linalg.norm(t1, axis=-1, keepdims=True)
    return t1, _cross(n, t1)


def friction_cone_edges(normal, mu: float, m: int = 8) -> np.ndarray:
    """(m,3) edges of the friction pyramid around the inward ``normal`` (normal part = 1)."""
    n = np.asarray(normal, float)
    n = n / np.linalg.norm(n)
    t1, t2 = _tangents(n)
    th = 2 * np.pi * np.arange(m) / m
    return n + mu * (np.cos(th)[:, None] * t1 + np.sin(th)[:, None] * t2)


def contact_wrenches(points, normals, mu: float, center, char_length: float, m: int = 8,
                     torsion=None) -> np.ndarray:
    """Generators of the contacts' wrench cones, ``(K*(m + 2*soft), 6)``, contact by contact.

    points, normals: (K,3), normals into the object. torsion: None (hard contacts) or (K,)
    torsional friction coefficients gamma (m): adds ``[n, (p-c) x n / L +- gamma n / L]`` after
    the contact's ``m`` pyramid edges (only where gamma > 0).
    """
    P = np.asarray(points, float).reshape(-1, 3)
    Nn = np.asarray(normals, float).reshape(-1, 3)
    if len(P) != len(Nn):
        raise ValueError("points and normals differ in length")
    if not (np.all(np.isfinite(P)) and np.all(np.isfinite(Nn))):
        raise ValueError("contact points/normals contain NaN")
    if not mu >= 0 or not char_length > 0:
        raise ValueError("mu must be >= 0 and char_length > 0")
    K = len(P)
    if K == 0:
        return np.zeros((0, 6))
    Nn = Nn / np.linalg.norm(Nn, axis=1, keepdims=True)
    r = P - np.asarray(center, float)
    t1, t2 = _tangents(Nn)
    th = 2 * np.pi * np.arange(m) / m
    f = Nn[:, None, :] + mu * (np.cos(th)[None, :, None] * t1[:, None, :] + np.sin(th)[None, :, None] * t2[:, None, :])
    edges = np.concatenate([f, _cross(r[:, None, :], f) / char_length], axis=2)          # (K,m,6)
    if torsion is None:
        return edges.reshape(-1, 6)
    gam = np.asarray(torsion, float).reshape(-1)
    tau = _cross(r, Nn) / char_length
    g = (gam / char_length)[:, None] * Nn
    tors = np.stack([np.hstack([Nn, tau + g]), np.hstack([Nn, tau - g])], axis=1)        # (K,2,6)
    soft = gam > 0
    if soft.all():
        return np.concatenate([edges, tors], axis=1).reshape(-1, 6)
    return np.vstack([np.vstack([edges[k], tors[k]]) if soft[k] else edges[k] for k in range(K)])


def _hull_membership(W: np.ndarray, p: np.ndarray) -> bool | None:
    """Whether the point ``p`` lies in conv(W) (rows of ``W``), by least-distance programming
    (Lawson and Hanson, *Solving Least Squares Problems*, ch. 23: an NNLS whose residual vanishes
    exactly when no direction separates ``p`` from every row): True (the residual is zero to
    round-off), False (a separating direction ``d`` with ``(w - p) . d >= 1`` for every row, the
    certificate checked), None (neither is certain: the caller decides another way)."""
    E = np.vstack([(W - p).T, np.ones(len(W))])
    f = np.zeros(E.shape[0])
    f[-1] = 1.0
    try:
        u, _ = nnls(E, f)
    except RuntimeError:          # iteration limit: undecided
        return None
    res = E @ u - f
    if np.abs(res).max() <= 1e-12:
        return True
    if res[-1] != 0.0:
        d = -res[:-1] / res[-1]
        if np.all((W - p) @ d >= 1.0 - 1e-9):
            return False
    return None


def epsilon_quality(wrenches: np.ndarray) -> float:
    """Distance from the origin to the boundary of conv(wrenches); 0 if not strictly inside."""
    W = np.asarray(wrenches, float)
    if len(W) < 7 or np.linalg.matrix_rank(W, tol=1e-9) < 6:
        return 0.0
    try:
        hull = ConvexHull(W)
    except QhullError:
        return 0.0
    offs = hull.equations[:, -1]        # n . x + off <= 0 inside, |n| = 1
    if np.any(offs >= -1e-12):
        return 0.0
    return float(-offs.max())


def _regular_simplex(n: int) -> np.ndarray:
    """(n+1, n) vertices of a regular simplex centred on the origin of R^n, at unit distance
    from it (its inscribed ball has radius 1/n)."""
    E = np.eye(n + 1) - 1.0 / (n + 1)
    basis = np.linalg.svd(E)[2][:n]          # the hyperplane sum(x) = 0
    V = E @ basis.T
    return V / np.linalg.norm(V, axis=1, keepdims=True)


_SIMPLEX6 = _regular_simplex(6)


def force_closure(wrenches: np.ndarray) -> bool:
    """``epsilon_quality(wrenches) > FC_EPS``, decided without the 6-D hull where it can be: the
    origin certified outside conv(wrenches) (no force closure), or the 7 vertices of a regular
    simplex about the origin at ``18 * FC_EPS`` certified inside (then the simplex, and the ball
    of radius ``3 * FC_EPS`` it contains, lie inside: force-closed). Only undecided cases build
    the hull. The same answer as the hull at a small fraction of its cost (tens of microseconds
    per certificate against ~8 ms for the hull of 40 generators)."""
    W = np.asarray(wrenches, float)
    if len(W) < 7 or W.shape[1] != 6:
        return epsilon_quality(W) > FC_EPS
    inside = _hull_membership(W, np.zeros(6))
    if inside is False:
        return False
    if inside and all(_hull_membership(W, v) for v in 18.0 * FC_EPS * _SIMPLEX6):
        return True
    return epsilon_quality(W) > FC_EPS


@dataclass(frozen=True)
class GraspQuality:
    force_closure: bool
    epsilon: float
    n_contacts: int


def contacts_to_arrays(contacts, mu: float, min_patch_radius: float):
    """(points (K,3), normals (K,3), gamma (K,)) of the non-None contacts."""
    cs = [c for c in contacts if c is not None]
    if not cs:
        return np.zeros((0, 3)), np.zeros((0, 3)), np.zeros(0)
    P = np.array([c.point for c in cs])
    N = np.array([c.normal for c in cs])
    g = np.array([2.0 / 3.0 * mu * max(c.patch_radius, min_patch_radius) for c in cs])
    return P, N, g


def _quality(contacts: list[Contact | None], mu, center, char_length, m, soft, min_patch_radius,
             required: int) -> GraspQuality:
    P, N, g = contacts_to_arrays(contacts, mu, min_patch_radius)
    if len(P) < required:
        return GraspQuality(False, 0.0, len(P))
    W = contact_wrenches(P, N, mu, center, char_length, m, g if soft else None)
    eps = epsilon_quality(W)
    return GraspQuality(eps > FC_EPS, eps, len(P))


def grasp_quality(contacts: GraspContacts, mu: float, center, char_length: float, m: int = 8,
                  soft: bool = True, min_patch_radius: float = 2e-3) -> GraspQuality:
    """Force closure and epsilon of a single parallel-jaw grasp (needs both contacts)."""
    return _quality(list(contacts.contacts), mu, center, char_length, m, soft, min_patch_radius, 2)


def dual_grasp_quality(a: GraspContacts, b: GraspContacts, mu: float, center, char_length: float,
                       m: int = 8, soft: bool = True, min_patch_radius: float = 2e-3) -> GraspQuality:
    """Force closure and epsilon of two grippers on one object (all four finger contacts)."""
    return _quality(list(a.contacts) + list(b.contacts), mu, center, char_length, m, soft,
                    min_patch_radius, 4)


def load_generators(points, normals, mu: float, com, m: int = 8, torsion=None) -> tuple[np.ndarray, np.ndarray]:
    """``(G (n_gen,6), contact (n_gen,))``: the wrench generators of :func:`load_factor`
    (:func:`contact_wrenches` about ``com``, torques in N m) and the contact each belongs to.
    Contacts are independent: the generators of two sets of contacts are the two sets' stacked."""
    P = np.asarray(points, float).reshape(-1, 3)
    G = contact_wrenches(P, normals, mu, com, 1.0, m, torsion)
    per = np.full(len(P), m) if torsion is None else m + 2 * (np.asarray(torsion, float).reshape(-1) > 0)
    return G, np.repeat(np.arange(len(P)), per)


def generators_load_factor(G: np.ndarray, groups: np.ndarray, weight_n: float,
                           max_normal_force: float) -> tuple[float, np.ndarray | None]:
    """``(s, y)``: :func:`load_factor` of the generators ``G`` (from :func:`load_generators`),
    each generator's normal force counted against its group's limit (``groups``: (n_gen,)), and
    the linear program's dual ``y`` (6,), scaled so that ``load_upper_bound(G', ., y)`` bounds any
    other generators' load factor (None when the program gave none)."""
    n_gen = len(G)
    if n_gen == 0 or not weight_n > 0 or not max_normal_force > 0:
        return 0.0, None
    # variables: lambda (n_gen) >= 0, s >= 0; maximise s
    c = np.zeros(n_gen + 1)
    c[-1] = -1.0
    A_eq = np.hstack([G.T, np.array([[0, 0, -weight_n, 0, 0, 0]], float).T])   # sum G.l - s W = 0
    grp = np.unique(np.asarray(groups), return_inverse=True)[1]
    A_ub = np.zeros((grp.max() + 1, n_gen + 1))
    A_ub[grp, np.arange(n_gen)] = 1.0                                     # normal force per contact (group)
    res = linprog(c, A_ub=A_ub, b_ub=np.full(len(A_ub), float(max_normal_force)), A_eq=A_eq, b_eq=np.zeros(6),
                  bounds=[(0, None)] * (n_gen + 1), method="highs")
    if res.status != 0:
        return 0.0, None
    y = getattr(getattr(res, "eqlin", None), "marginals", None)
    y = None if y is None else np.asarray(y, float)
    return float(res.x[-1]), (y if y is not None and y[2] > 1e-12 else None)


def load_upper_bound(G: np.ndarray, groups: np.ndarray, weight_n: float, max_normal_force: float,
                     Y: np.ndarray) -> float:
    """An upper bound on :func:`generators_load_factor` without a linear program: for any ``y``
    with ``y_z > 0`` (the rows of ``Y``, (k,6)), weak duality gives ``s W y_z = sum_i l_i (G_i . y)
    <= F sum_groups max(0, max_(i in group) G_i . y)`` (each group's generators share at most
    ``F`` of normal force). The smallest over ``Y``; inf when ``Y`` is empty. Duals of programs on
    similar contacts (``generators_load_factor``'s ``y``) make it tight."""
    Y = np.asarray(Y, float).reshape(-1, 6)
    Y = Y[Y[:, 2] > 1e-12]
    if len(Y) == 0 or len(G) == 0:
        return float("inf") if len(G) else 0.0
    S = G @ Y.T                                                          # (n_gen, k)
    grp = np.unique(np.asarray(groups), return_inverse=True)[1]
    M = np.full((grp.max() + 1, len(Y)), -np.inf)
    np.maximum.at(M, grp, S)
    b = float(max_normal_force) * np.maximum(M, 0.0).sum(0) / (float(weight_n) * Y[:, 2])
    return float(b.min())


def load_factor(points, normals, mu: float, com, weight_n: float, max_normal_force: float, m: int = 8,
                torsion=None, groups=None) -> float:
    """How many times its own weight an object can be held by these contacts: the largest s
    such that contact forces inside their friction cones (``m``-sided) balance s times the
    weight ``weight_n`` (N, along -z) acting at ``com``, forces and torques (about ``com``)
    alike. 0 when no such forces exist (the contacts let the object fall or tip). The normal
    force is at most ``max_normal_force`` (N) per contact, or per group of contacts that share
    one pad (``groups``: (K,) int, e.g. the corners of a pad's contact patch). torsion:
    optional (K,) torsional friction lengths gamma (m) of soft contacts. A linear program (HiGHS).
    """
    P = np.asarray(points, float).reshape(-1, 3)
    if len(P) == 0 or not weight_n > 0 or not max_normal_force > 0:
        return 0.0
    G, contact = load_generators(P, normals, mu, com, m, torsion)
    grp = np.arange(len(P)) if groups is None else np.asarray(groups)
    return generators_load_factor(G, grp[contact], weight_n, max_normal_force)[0]


#: Load capacities of one parallel-jaw pinch at F mu = 20 N (the Baxter electric gripper's 20 N
#: per finger, mu = 1), both scaling with F mu: the torque about the closing axis that the pads'
#: friction carries (spin; the contact model predicts 0.885 N m for the pad contacts of a held
#: bar) and the couple about an axis across it that the two pads' pressure carries (virtual
#: work: F (L + mu t) = 1.12 N m for the 42 mm pads on a 15 mm bar). `bench judge` measures
#: 0.914 and 1.205 N m in the physics judge (docs/judge.md, "Validation").
SPIN_CAPACITY_NM, COUPLE_CAPACITY_NM, CAPACITY_AT_FMU = 0.9, 1.2, 20.0


def pinch_load_ratio(poses, com, weight_n: float, grip_force: float, friction: float) -> np.ndarray:
    """(N,) how much of what a pinch can carry the weight's torque asks, per grasp ``poses``
    (N,4,4; closing axis = grasp x; the frame's z is up): the gravity torque of ``weight_n``
    acting at ``com`` about each grasp centre, split into the part about the closing axis
    (against the pads' spin capacity) and the rest (against the jaws' couple), combined as one
    ellipsoidal ratio. Below 1 the pinch is predicted to hold the torque statically; a long
    handle's grasps near the COM, with a vertical closing axis, score lowest."""
    P = np.asarray(poses, float).reshape(-1, 4, 4)
    k = float(grip_force) * float(friction) / CAPACITY_AT_FMU
    w = np.array([0.0, 0.0, -float(weight_n)])
    tau = np.cross(np.asarray(com, float)[None, :] - P[:, :3, 3], w[None, :])
    xc = P[:, :3, 0]
    t_par = np.abs(np.sum(tau * xc, axis=1))
    t_perp = np.linalg.norm(tau - np.sum(tau * xc, axis=1, keepdims=True) * xc, axis=1)
    return np.hypot(t_par / (SPIN_CAPACITY_NM * k), t_perp / (COUPLE_CAPACITY_NM * k))
