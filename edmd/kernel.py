"""The event-driven kernel: prediction, calendar, cell list, collision rules.

Inelastic hard disks in 2D under uniform gravity g along -y (Hong &
McLennan 1992). Between events every disk flies on an exact parabola; the
state of disk i is stored at its own time t0_i (lazy update), and its
position at a later time t is x0 + vx (t - t0), y0 + vy (t - t0) - g (t - t0)^2/2.

Units: whatever the caller uses (the scenes use L = m = kT = 1): lengths
[L], times [T], velocities [L/T], masses [M].

Calendar: one predicted event per disk (the earliest of its pair
collisions with the disks of the 3 x 3 cells around it, its wall, floor,
corner and exit events, and its next cell crossing), kept in an indexed
binary min-heap over the disks. An event with a partner disk j records j's
collision count at prediction time; when it comes up and j has collided
since, it is stale and the disk is predicted anew (lazy invalidation).
Every pair within reach is looked at by one of its two disks: the one that
last changed course or came into the other's 3 x 3 window. (Also putting
the pair in the partner's calendar entry when it is earlier than the
partner's own event, and keeping a second candidate per disk so that a
cell crossing scans only the cells coming into view, were both measured
slower: more stale events, and loops the compiler cannot unroll; see
edmd/bench.py.)

Collision rule (the paper's, with a tangential restitution): with n the
unit vector between the centres at contact and v the relative velocity,
v_n' = -e v_n, v_t' = e_t v_t, momentum conserved with the two masses, no
spin (e_t = e is the paper's v' = e (v - 2 n (n.v))). Walls, the floor and
the hole's corners are infinite masses with the same rule and their own
tangential restitution e_t_wall.

TC model (Luding & McNamara, Granular Matter 1, 113 (1998)): every disk
keeps the time t_last of its last collision, with a disk or with any wall,
floor or corner (exits and cell crossings do not count). A disk-disk
collision at time t is elastic (e = e_t = 1) when t - t_last < t_c for
EITHER of the two disks; a disk-wall collision when t - t_last < t_c for
the disk. Both disks' t_last become t after the collision, elastic or not.
t_c = 0 is the plain inelastic model.

Inelastic collapse: a collision of a disk less than collapse_dt after its
previous one is rapid; collapse_n consecutive rapid collisions of one disk
stop the run (status COLLAPSE) and name the disk, its partner and the time.

Floors (floor mode): 0 none, 1 fixed, 2 the paper's stationary vibrated
floor (stays at y = 0, gives the momentum of a floor moving with
v_w = A omega sin(omega t): v_y' = -e v_y + (1 + e) v_w, but never less
than min(-e v_y, v_floor_min): a receding floor neither sends a disk back
into it nor stops it), 3 the moving floor y_w = A (1 - cos omega t) (found
by conservative advancement of the parabola against the cosine).
"""
import math

import numpy as np
from numba import njit

INF = np.inf

# columns of the float state S (N, 8)
X, Y, VX, VY, T0, RAD, MASS, TLAST = 0, 1, 2, 3, 4, 5, 6, 7
NS = 8
# columns of the int state I (N, 5)
CNT, CELL, SLOT, ACTIVE, RAPID = 0, 1, 2, 3, 4
NI = 5

# event codes: a partner >= 0 is a disk
EV_NONE = -1
EV_LEFT = -2
EV_RIGHT = -3
EV_FLOOR = -4        # the floor y = 0 from above (or the moving floor)
EV_UNDER = -5        # the floor y = 0 from below (beside a hole)
EV_LID = -6
EV_CORNER_LO = -7
EV_CORNER_HI = -8
EV_EXIT = -10
EV_XM = -11
EV_XP = -12
EV_YM = -13
EV_YP = -14
EV_RECHECK = -15

# float parameters P
P_LX, P_LY, P_G, P_E, P_ET, P_ETW, P_TC = 0, 1, 2, 3, 4, 5, 6
P_HLO, P_HHI, P_EXIT, P_A, P_OM, P_VFMIN = 7, 8, 9, 10, 11, 12
P_CDT, P_GX0, P_GY0, P_CW, P_CH, P_HORIZON = 13, 14, 15, 16, 17, 18
# the side walls stand P_SC outside x = 0 and x = P_LX (Box.side_clearance)
P_SC = 19
NP_ = 20
# int parameters IP
IP_PERIODIC, IP_FLOOR, IP_HOLE, IP_LID, IP_SIDES, IP_EXIT = 0, 1, 2, 3, 4, 5
IP_NX, IP_NY, IP_CAP, IP_CN = 6, 7, 8, 9
NIP = 10
FLOOR_NONE, FLOOR_FIXED, FLOOR_KICK, FLOOR_MOVING = 0, 1, 2, 3

# counters C (int64)
C_EVENTS, C_DD, C_DW, C_TC_DD, C_TC_DW, C_CELL, C_INVALID, C_EXITS = 0, 1, 2, 3, 4, 5, 6, 7
C_CORNER, C_FLOOR, C_COL_I, C_COL_J, C_RECHECK, C_CLAMP, C_XB, C_GRAZE = 8, 9, 10, 11, 12, 13, 14, 15
NC = 16
# float accumulators F
F_VIRIAL, F_DISS, F_TIME, F_COL_T, F_COL_DT = 0, 1, 2, 3, 4
NF = 5

# return status of advance()
ST_OK, ST_COLLAPSE, ST_BUDGET, ST_OVERFLOW, ST_XBFULL, ST_EXITS, ST_NAN = 0, 1, 2, 3, 4, 5, 6

# columns of the exit buffer XB
XB_T, XB_ID, XB_X, XB_Y, XB_VX, XB_VY = 0, 1, 2, 3, 4, 5


# ---- the calendar: an indexed binary min-heap over the disks -------------------
@njit(cache=True)
def heap_up(heap, hpos, key, k):
    i = heap[k]
    ki = key[i]
    while k > 0:
        p = (k - 1) >> 1
        j = heap[p]
        if key[j] <= ki:
            break
        heap[k] = j
        hpos[j] = k
        k = p
    heap[k] = i
    hpos[i] = k


@njit(cache=True)
def heap_down(heap, hpos, key, k):
    n = heap.shape[0]
    i = heap[k]
    ki = key[i]
    while True:
        c = 2 * k + 1
        if c >= n:
            break
        if c + 1 < n and key[heap[c + 1]] < key[heap[c]]:
            c += 1
        j = heap[c]
        if key[j] >= ki:
            break
        heap[k] = j
        hpos[j] = k
        k = c
    heap[k] = i
    hpos[i] = k


@njit(cache=True)
def heap_update(heap, hpos, key, i):
    k = hpos[i]
    if k > 0 and key[heap[(k - 1) >> 1]] > key[i]:
        heap_up(heap, hpos, key, k)
    else:
        heap_down(heap, hpos, key, k)


@njit(cache=True)
def heap_build(heap, hpos, key):
    n = heap.shape[0]
    for k in range(n):
        heap[k] = k
        hpos[k] = k
    for k in range(n // 2 - 1, -1, -1):
        heap_down(heap, hpos, key, k)


# ---- flights ----------------------------------------------------------------------
@njit(cache=True, inline="always")
def fall_time(h, vy, g):
    """Time for a centre to drop by h >= 0 [T] (vy: its vertical velocity),
    inf if it never does."""
    if g > 0.0:
        s = math.sqrt(vy * vy + 2.0 * g * h)
        if vy >= 0.0:
            return (vy + s) / g
        d = s - vy
        return 2.0 * h / d if d > 0.0 else 0.0
    if vy < 0.0:
        return h / (-vy)
    return INF


@njit(cache=True, inline="always")
def rise_time(h, vy, g):
    """Time for a centre to rise by h >= 0 [T], inf if it never does."""
    if vy <= 0.0:
        return INF
    if g > 0.0:
        d = vy * vy - 2.0 * g * h
        if d < 0.0:
            return INF
        return 2.0 * h / (vy + math.sqrt(d))
    return h / vy


@njit(cache=True)
def advance_disk(S, i, t, g):
    """Bring disk i's stored state to time t (exact parabola)."""
    dt = t - S[i, T0]
    if dt != 0.0:
        S[i, X] += S[i, VX] * dt
        S[i, Y] += (S[i, VY] - 0.5 * g * dt) * dt
        S[i, VY] -= g * dt
        S[i, T0] = t


# ---- corner (a fixed point) against a parabola ----------------------------------
@njit(cache=True, inline="always")
def _corner_f(dx, dy, vx, vy, g, r2, s):
    p = dx + vx * s
    q = dy + (vy - 0.5 * g * s) * s
    return p * p + q * q - r2


@njit(cache=True, inline="always")
def _corner_fp(dx, dy, vx, vy, g, s):
    p = dx + vx * s
    q = dy + (vy - 0.5 * g * s) * s
    return 2.0 * (p * vx + q * (vy - g * s))


@njit(cache=True)
def _bisect_fp(dx, dy, vx, vy, g, a, b):
    fa = _corner_fp(dx, dy, vx, vy, g, a)
    for _ in range(200):
        m = 0.5 * (a + b)
        if m <= a or m >= b:
            break
        fm = _corner_fp(dx, dy, vx, vy, g, m)
        if (fm > 0.0) == (fa > 0.0):
            a, fa = m, fm
        else:
            b = m
    return 0.5 * (a + b)


@njit(cache=True)
def corner_time(dx, dy, vx, vy, g, r, horizon):
    """First time in (0, horizon] at which a disk of radius r, centre at
    (dx, dy) from a fixed point with velocity (vx, vy) under gravity g,
    touches the point while approaching; inf if none. f = |p(s)|^2 - r^2
    is a quartic: its derivative's monotone pieces come from the roots of
    f'' (a quadratic), f's from the roots of f' found on those pieces by
    bisection, and the contact by bisection on the first piece where f
    changes sign from + to -."""
    r2 = r * r
    f0 = dx * dx + dy * dy - r2
    fp0 = 2.0 * (dx * vx + dy * vy)
    if f0 <= 0.0:
        return 0.0 if fp0 < 0.0 else (INF if g == 0.0 else _corner_scan(dx, dy, vx, vy, g, r2, horizon, True))
    if g == 0.0:
        b = dx * vx + dy * vy
        if b >= 0.0:
            return INF
        v2 = vx * vx + vy * vy
        disc = b * b - v2 * f0
        if disc < 0.0:
            return INF
        s = f0 / (-b + math.sqrt(disc))
        return s if s <= horizon else INF
    return _corner_scan(dx, dy, vx, vy, g, r2, horizon, False)


@njit(cache=True)
def _corner_scan(dx, dy, vx, vy, g, r2, horizon, inside):
    if not (horizon < INF):
        horizon = 1.0
    # roots of f'' = 3 g^2 s^2 - 6 g vy s + 2 (vx^2 + vy^2 - g dy)
    pts = np.empty(8)
    npts = 0
    pts[npts] = 0.0
    npts += 1
    disc = vy * vy - (2.0 / 3.0) * (vx * vx + vy * vy - g * dy)
    if disc > 0.0:
        sq = math.sqrt(disc)
        for s in ((vy - sq) / g, (vy + sq) / g):
            if 0.0 < s < horizon:
                pts[npts] = s
                npts += 1
    pts[npts] = horizon
    npts += 1
    # f' monotone on each piece: its roots split f into monotone pieces
    brk = np.empty(8)
    nb = 0
    brk[nb] = 0.0
    nb += 1
    for k in range(npts - 1):
        a, b = pts[k], pts[k + 1]
        fa = _corner_fp(dx, dy, vx, vy, g, a)
        fb = _corner_fp(dx, dy, vx, vy, g, b)
        if (fa > 0.0) != (fb > 0.0) and fa != 0.0:
            brk[nb] = _bisect_fp(dx, dy, vx, vy, g, a, b)
            nb += 1
    brk[nb] = horizon
    nb += 1
    for k in range(nb - 1):
        a, b = brk[k], brk[k + 1]
        fa = _corner_f(dx, dy, vx, vy, g, r2, a)
        fb = _corner_f(dx, dy, vx, vy, g, r2, b)
        if inside and k == 0:
            # starting in contact and leaving: skip the first piece
            continue
        if fa > 0.0 and fb <= 0.0:
            for _ in range(200):
                m = 0.5 * (a + b)
                if m <= a or m >= b:
                    break
                if _corner_f(dx, dy, vx, vy, g, r2, m) > 0.0:
                    a = m
                else:
                    b = m
            return a
    return INF


# ---- the moving floor y_w = A (1 - cos omega t) ---------------------------------
@njit(cache=True)
def moving_floor_time(t, y, vy, g, r, A, om, horizon):
    """(time from t, found) of the first contact of a disk (centre height
    y, vertical velocity vy at time t, radius r) with the floor at
    A (1 - cos(om t)), by conservative advancement: f = y(s) - r - y_w(t+s)
    has |f''| <= g + A om^2 = M, so f cannot reach 0 before the positive
    root of f + f' s - M s^2 / 2. Returns (s, 1) at contact (gap below
    1e-13 r, approaching), (s, 0) to look again at s (no convergence within
    the iteration budget), (inf, 0) when nothing happens before horizon."""
    M = g + A * om * om
    s = 0.0
    eps = 1e-13 * r
    for _ in range(400):
        tt = t + s
        f = y + (vy - 0.5 * g * s) * s - r - A * (1.0 - math.cos(om * tt))
        fp = vy - g * s - A * om * math.sin(om * tt)
        if f <= eps and fp < 0.0:
            return s, 1
        if f < 0.0:
            f = 0.0
        d = math.sqrt(fp * fp + 2.0 * M * f)
        if fp > 0.0:
            step = (fp + d) / M
        elif d - fp > 0.0:
            step = 2.0 * f / (d - fp)
        else:
            step = 0.0
        if step < 1e-15 * (1.0 + abs(tt)):
            step = 1e-15 * (1.0 + abs(tt))
        s += step
        if s > horizon:
            return INF, 0
    return s, 0


# ---- pair prediction ---------------------------------------------------------
@njit(cache=True, inline="always")
def _min_image(d, L):
    return d - L * math.floor(d / L + 0.5)


@njit(cache=True)
def pair_time(S, i, j, t, g, periodic, LX, LY, xi, yi, vxi, vyi):
    """Absolute time of the next collision of disks i (state at t given)
    and j, or inf. The relative motion is linear (same acceleration)."""
    dtj = t - S[j, T0]
    xj = S[j, X] + S[j, VX] * dtj
    yj = S[j, Y] + (S[j, VY] - 0.5 * g * dtj) * dtj
    dx = xi - xj
    dy = yi - yj
    if periodic:
        dx = _min_image(dx, LX)
        dy = _min_image(dy, LY)
    dvx = vxi - S[j, VX]
    dvy = vyi - (S[j, VY] - g * dtj)
    b = dx * dvx + dy * dvy
    if b >= 0.0:
        return INF
    sig = S[i, RAD] + S[j, RAD]
    c = dx * dx + dy * dy - sig * sig
    if c <= 0.0:
        return t
    v2 = dvx * dvx + dvy * dvy
    disc = b * b - v2 * c
    if disc < 0.0:
        return INF
    return t + c / (-b + math.sqrt(disc))


# ---- prediction of one disk's next event ---------------------------------------
@njit(cache=True)
def predict(i, t, S, I, EVT, EVK, EVC, heap, hpos, cell_n, cell_m, P, IP):
    """Predict disk i's next event from time t (all events before t done)
    and put it in the calendar: its next cell crossing, walls, pair
    collisions with the disks of the 3 x 3 cells around it, then the hole's
    corners and the moving floor within the horizon of those (the disk
    stays in its cell until its next crossing, and only a disk in a cell
    next to them can reach them before)."""
    g = P[P_G]
    dt0 = t - S[i, T0]
    x = S[i, X] + S[i, VX] * dt0
    y = S[i, Y] + (S[i, VY] - 0.5 * g * dt0) * dt0
    vx = S[i, VX]
    vy = S[i, VY] - g * dt0
    r = S[i, RAD]
    periodic = IP[IP_PERIODIC] != 0
    LX = P[P_LX]
    LY = P[P_LY]
    nx = IP[IP_NX]
    ny = IP[IP_NY]
    best = INF
    bk = EV_NONE
    bc = 0

    # cell crossing
    c = I[i, CELL]
    cx = c % nx
    cy = c // nx
    CW = P[P_CW]
    CH = P[P_CH]
    xl = P[P_GX0] + cx * CW
    yb = P[P_GY0] + cy * CH
    if vx > 0.0 and (periodic or cx < nx - 1):
        h = xl + CW - x
        s = (h if h > 0.0 else 0.0) / vx
        if t + s < best:
            best = t + s
            bk = EV_XP
    elif vx < 0.0 and (periodic or cx > 0):
        h = x - xl
        s = (h if h > 0.0 else 0.0) / (-vx)
        if t + s < best:
            best = t + s
            bk = EV_XM
    up = INF
    if periodic or cy < ny - 1:
        h = yb + CH - y
        up = rise_time(h if h > 0.0 else 0.0, vy, g)
        if t + up < best:
            best = t + up
            bk = EV_YP
    if up == INF and (periodic or cy > 0):
        h = y - yb
        s = fall_time(h if h > 0.0 else 0.0, vy, g)
        if t + s < best:
            best = t + s
            bk = EV_YM

    # side walls and lid
    if IP[IP_SIDES] != 0:
        if vx < 0.0:
            h = x - r + P[P_SC]
            s = (h if h > 0.0 else 0.0) / (-vx)
            if t + s < best:
                best = t + s
                bk = EV_LEFT
        elif vx > 0.0:
            h = LX + P[P_SC] - r - x
            s = (h if h > 0.0 else 0.0) / vx
            if t + s < best:
                best = t + s
                bk = EV_RIGHT
    if IP[IP_LID] != 0:
        h = LY - r - y
        s = rise_time(h if h > 0.0 else 0.0, vy, g)
        if t + s < best:
            best = t + s
            bk = EV_LID

    # floor
    fm = IP[IP_FLOOR]
    hole = IP[IP_HOLE] != 0
    hlo = P[P_HLO]
    hhi = P[P_HHI]
    if fm == FLOOR_FIXED or fm == FLOOR_KICK:
        if y > 0.0:
            h = y - r
            s = fall_time(h if h > 0.0 else 0.0, vy, g)
            if t + s < best:
                xs = x + vx * s
                if (not hole) or xs <= hlo or xs >= hhi:
                    best = t + s
                    bk = EV_FLOOR
        elif hole and y < 0.0:
            h = -r - y
            s = rise_time(h if h > 0.0 else 0.0, vy, g)
            if t + s < best:
                xs = x + vx * s
                if xs <= hlo or xs >= hhi:
                    best = t + s
                    bk = EV_UNDER
    elif fm == FLOOR_MOVING:
        A = P[P_A]
        if yb <= 2.0 * A + r:
            s, found = moving_floor_time(t, y, vy, g, r, A, P[P_OM], best - t)
            if t + s < best:
                best = t + s
                bk = EV_FLOOR if found == 1 else EV_RECHECK
    if IP[IP_EXIT] != 0:
        h = y - P[P_EXIT]
        s = fall_time(h if h > 0.0 else 0.0, vy, g)
        if t + s < best:
            best = t + s
            bk = EV_EXIT

    # neighbours in the 3 x 3 cells
    for ddy in range(-1, 2):
        yy = cy + ddy
        if yy < 0 or yy >= ny:
            if not periodic:
                continue
            yy = (yy + ny) % ny
        for ddx in range(-1, 2):
            xx = cx + ddx
            if xx < 0 or xx >= nx:
                if not periodic:
                    continue
                xx = (xx + nx) % nx
            cc = yy * nx + xx
            for k in range(cell_n[cc]):
                j = cell_m[cc, k]
                if j == i:
                    continue
                tij = pair_time(S, i, j, t, g, periodic, LX, LY, x, y, vx, vy)
                if tij < best:
                    best = tij
                    bk = j
                    bc = I[j, CNT]

    # the hole's corners, within the horizon of the events found
    if hole:
        for which in range(2):
            ccx = hlo if which == 0 else hhi
            kx = int(math.floor((ccx - P[P_GX0]) / CW))
            ky = int(math.floor((0.0 - P[P_GY0]) / CH))
            if abs(kx - cx) <= 1 and abs(ky - cy) <= 1:
                hz = best - t
                if not (hz < INF):
                    hz = P[P_HORIZON]
                s = corner_time(x - ccx, y, vx, vy, g, r, hz)
                if t + s < best:
                    best = t + s
                    bk = EV_CORNER_LO if which == 0 else EV_CORNER_HI

    if not (best < INF):
        best = t + P[P_HORIZON]
        bk = EV_RECHECK
    EVT[i] = best
    EVK[i] = bk
    EVC[i] = bc
    heap_update(heap, hpos, EVT, i)


# ---- collision rules -------------------------------------------------------------
@njit(cache=True, inline="always")
def _rapid(S, I, k, t, P, IP):
    """Count a collision of disk k at t for the collapse detector; True
    when collapse_n consecutive ones came less than collapse_dt apart."""
    if t - S[k, TLAST] < P[P_CDT]:
        I[k, RAPID] += 1
    else:
        I[k, RAPID] = 0
    return I[k, RAPID] >= IP[IP_CN]


@njit(cache=True)
def collide_pair(S, I, i, j, t, P, IP, C, F):
    """Disks i and j collide at t. Returns 1 if this is a collapse."""
    g = P[P_G]
    advance_disk(S, i, t, g)
    advance_disk(S, j, t, g)
    dx = S[i, X] - S[j, X]
    dy = S[i, Y] - S[j, Y]
    if IP[IP_PERIODIC] != 0:
        dx = _min_image(dx, P[P_LX])
        dy = _min_image(dy, P[P_LY])
    d = math.sqrt(dx * dx + dy * dy)
    nx = dx / d
    ny = dy / d
    dvx = S[i, VX] - S[j, VX]
    dvy = S[i, VY] - S[j, VY]
    # the approach test exactly as pair_time makes it (b < 0), so that a
    # pair predicted to collide does collide, however slowly it approaches
    b = dx * dvx + dy * dvy
    if b >= 0.0:
        # not approaching (round-off): no impulse; counted as rapid, so
        # that a pair that keeps coming back at the same time is caught
        C[C_GRAZE] += 1
        collapse = 0
        if _rapid(S, I, i, t, P, IP) or _rapid(S, I, j, t, P, IP):
            collapse = 1
            C[C_COL_I] = i
            C[C_COL_J] = j
            F[F_COL_T] = t
            F[F_COL_DT] = 0.0
        S[i, TLAST] = t
        S[j, TLAST] = t
        return collapse
    vn = b / d
    vtx = dvx - vn * nx
    vty = dvy - vn * ny
    tc = P[P_TC]
    if t - S[i, TLAST] < tc or t - S[j, TLAST] < tc:
        e = 1.0
        et = 1.0
        C[C_TC_DD] += 1
    else:
        e = P[P_E]
        et = P[P_ET]
    # change of the relative velocity
    ddx = -(1.0 + e) * vn * nx - (1.0 - et) * vtx
    ddy = -(1.0 + e) * vn * ny - (1.0 - et) * vty
    mi = S[i, MASS]
    mj = S[j, MASS]
    fi = mj / (mi + mj)
    fj = mi / (mi + mj)
    S[i, VX] += fi * ddx
    S[i, VY] += fi * ddy
    S[j, VX] -= fj * ddx
    S[j, VY] -= fj * ddy
    mu = mi * fi
    F[F_VIRIAL] += d * mu * (1.0 + e) * (-vn)
    F[F_DISS] += 0.5 * mu * ((1.0 - e * e) * vn * vn
                              + (1.0 - et * et) * (vtx * vtx + vty * vty))
    C[C_DD] += 1
    collapse = 0
    if _rapid(S, I, i, t, P, IP) or _rapid(S, I, j, t, P, IP):
        collapse = 1
        C[C_COL_I] = i
        C[C_COL_J] = j
        F[F_COL_T] = t
        F[F_COL_DT] = max(t - S[i, TLAST], t - S[j, TLAST])
    S[i, TLAST] = t
    S[j, TLAST] = t
    I[i, CNT] += 1
    I[j, CNT] += 1
    return collapse


@njit(cache=True)
def collide_wall(S, I, i, t, code, P, IP, C, F):
    """Disk i meets a wall (code) at t. Returns 1 if this is a collapse."""
    g = P[P_G]
    advance_disk(S, i, t, g)
    vx = S[i, VX]
    vy = S[i, VY]
    fm = IP[IP_FLOOR]
    if code == EV_LEFT:
        nx, ny = 1.0, 0.0
    elif code == EV_RIGHT:
        nx, ny = -1.0, 0.0
    elif code == EV_FLOOR:
        nx, ny = 0.0, 1.0
    elif code == EV_UNDER or code == EV_LID:
        nx, ny = 0.0, -1.0
    else:
        cxp = P[P_HLO] if code == EV_CORNER_LO else P[P_HHI]
        dx = S[i, X] - cxp
        dy = S[i, Y]
        d = math.sqrt(dx * dx + dy * dy)
        nx, ny = dx / d, dy / d
        C[C_CORNER] += 1
    vw = 0.0
    if code == EV_FLOOR and (fm == FLOOR_KICK or fm == FLOOR_MOVING):
        vw = P[P_A] * P[P_OM] * math.sin(P[P_OM] * t)
    vn = (vx * nx + vy * ny) - vw * ny
    if fm == FLOOR_KICK and code == EV_FLOOR:
        vn = vx * nx + vy * ny  # the stationary floor: approach to y = 0
    if code == EV_CORNER_LO or code == EV_CORNER_HI:
        vn = (dx * vx + dy * vy) / d  # as corner_time tests the approach
    if vn >= 0.0:
        # not approaching (a disk at rest in contact, or round-off): no
        # impulse, but it counts for the collapse detector (a disk at rest
        # on a floor under gravity meets it again at once, for ever)
        C[C_GRAZE] += 1
        collapse = 0
        if _rapid(S, I, i, t, P, IP):
            collapse = 1
            C[C_COL_I] = i
            C[C_COL_J] = code
            F[F_COL_T] = t
            F[F_COL_DT] = t - S[i, TLAST]
        S[i, TLAST] = t
        return collapse
    tc = P[P_TC]
    if t - S[i, TLAST] < tc:
        e = 1.0
        et = 1.0
        C[C_TC_DW] += 1
    else:
        e = P[P_E]
        et = P[P_ETW]
    m = S[i, MASS]
    if code == EV_FLOOR and fm == FLOOR_KICK:
        # the paper's stationary vibrated floor
        new_vy = -e * vy + (1.0 + e) * vw
        floor_min = min(-e * vy, P[P_VFMIN])
        if new_vy < floor_min:
            new_vy = floor_min
            C[C_CLAMP] += 1
        new_vx = et * vx
        F[F_DISS] += 0.5 * m * (vx * vx + vy * vy - new_vx * new_vx - new_vy * new_vy)
        S[i, VX] = new_vx
        S[i, VY] = new_vy
        C[C_FLOOR] += 1
    else:
        # relative to the wall (the moving floor moves with vw along y)
        ux = vx
        uy = vy - vw
        un = ux * nx + uy * ny
        utx = ux - un * nx
        uty = uy - un * ny
        S[i, VX] = -e * un * nx + et * utx
        S[i, VY] = -e * un * ny + et * uty + vw
        F[F_DISS] += 0.5 * m * ((1.0 - e * e) * un * un + (1.0 - et * et) * (utx * utx + uty * uty))
        if code == EV_FLOOR:
            C[C_FLOOR] += 1
    C[C_DW] += 1
    collapse = 0
    if _rapid(S, I, i, t, P, IP):
        collapse = 1
        C[C_COL_I] = i
        C[C_COL_J] = code
        F[F_COL_T] = t
        F[F_COL_DT] = t - S[i, TLAST]
    S[i, TLAST] = t
    I[i, CNT] += 1
    return collapse


# ---- the cell list ----------------------------------------------------------------
@njit(cache=True)
def cell_remove(I, cell_n, cell_m, i):
    c = I[i, CELL]
    s = I[i, SLOT]
    last = cell_n[c] - 1
    j = cell_m[c, last]
    cell_m[c, s] = j
    I[j, SLOT] = s
    cell_n[c] = last


@njit(cache=True)
def cell_insert(I, cell_n, cell_m, i, c):
    """Put disk i in cell c; False if the cell is full."""
    s = cell_n[c]
    if s >= cell_m.shape[1]:
        return False
    cell_m[c, s] = i
    cell_n[c] = s + 1
    I[i, CELL] = c
    I[i, SLOT] = s
    return True


@njit(cache=True)
def cell_of(x, y, P, IP):
    nx = IP[IP_NX]
    ny = IP[IP_NY]
    kx = int(math.floor((x - P[P_GX0]) / P[P_CW]))
    ky = int(math.floor((y - P[P_GY0]) / P[P_CH]))
    if IP[IP_PERIODIC] != 0:
        kx = kx % nx
        ky = ky % ny
    else:
        kx = min(max(kx, 0), nx - 1)
        ky = min(max(ky, 0), ny - 1)
    return ky * nx + kx


@njit(cache=True)
def build_cells(S, I, cell_n, cell_m, P, IP, t):
    """Sort every active disk into its cell (positions at t). False if a
    cell overflows."""
    cell_n[:] = 0
    g = P[P_G]
    for i in range(S.shape[0]):
        if I[i, ACTIVE] == 0:
            I[i, CELL] = -1
            continue
        dt = t - S[i, T0]
        x = S[i, X] + S[i, VX] * dt
        y = S[i, Y] + (S[i, VY] - 0.5 * g * dt) * dt
        if not cell_insert(I, cell_n, cell_m, i, cell_of(x, y, P, IP)):
            return False
    return True


@njit(cache=True)
def predict_all(S, I, EVT, EVK, EVC, heap, hpos, cell_n, cell_m, P, IP, t):
    """Forget every event and predict every active disk from time t."""
    n = S.shape[0]
    for i in range(n):
        EVT[i] = INF
        EVK[i] = EV_NONE
        EVC[i] = 0
    heap_build(heap, hpos, EVT)
    for i in range(n):
        if I[i, ACTIVE] != 0:
            predict(i, t, S, I, EVT, EVK, EVC, heap, hpos, cell_n, cell_m, P, IP)


# ---- the event loop -----------------------------------------------------------------
@njit(cache=True)
def advance(S, I, EVT, EVK, EVC, heap, hpos, cell_n, cell_m, P, IP, C, F, XB,
            t_end, max_events, stop_exits):
    """Process events in time order up to t_end (no event later than t_end
    is done), at most max_events of them, stopping also when the exits
    counted reach stop_exits. Returns a status ST_*; F[F_TIME] is the time
    reached."""
    g = P[P_G]
    nx = IP[IP_NX]
    ny = IP[IP_NY]
    done = 0
    while True:
        i = heap[0]
        t = EVT[i]
        if t > t_end:
            F[F_TIME] = t_end
            return ST_OK
        if done >= max_events:
            return ST_BUDGET
        if not (t == t):
            return ST_NAN
        done += 1
        C[C_EVENTS] += 1
        F[F_TIME] = t
        k = EVK[i]
        if k >= 0:
            if I[k, CNT] != EVC[i] or I[k, ACTIVE] == 0:
                C[C_INVALID] += 1
                predict(i, t, S, I, EVT, EVK, EVC, heap, hpos, cell_n, cell_m, P, IP)
                continue
            col = collide_pair(S, I, i, k, t, P, IP, C, F)
            predict(i, t, S, I, EVT, EVK, EVC, heap, hpos, cell_n, cell_m, P, IP)
            predict(k, t, S, I, EVT, EVK, EVC, heap, hpos, cell_n, cell_m, P, IP)
            if col:
                return ST_COLLAPSE
        elif k <= EV_XM and k >= EV_YP:
            C[C_CELL] += 1
            advance_disk(S, i, t, g)
            c = I[i, CELL]
            cx = c % nx
            cy = c // nx
            if k == EV_XP:
                cx += 1
                if cx >= nx:
                    cx = 0
                    S[i, X] -= P[P_LX]
            elif k == EV_XM:
                cx -= 1
                if cx < 0:
                    cx = nx - 1
                    S[i, X] += P[P_LX]
            elif k == EV_YP:
                cy += 1
                if cy >= ny:
                    cy = 0
                    S[i, Y] -= P[P_LY]
            else:
                cy -= 1
                if cy < 0:
                    cy = ny - 1
                    S[i, Y] += P[P_LY]
            cell_remove(I, cell_n, cell_m, i)
            if not cell_insert(I, cell_n, cell_m, i, cy * nx + cx):
                return ST_OVERFLOW
            predict(i, t, S, I, EVT, EVK, EVC, heap, hpos, cell_n, cell_m, P, IP)
        elif k == EV_EXIT:
            advance_disk(S, i, t, g)
            n_xb = C[C_XB]
            if n_xb >= XB.shape[0]:
                C[C_EVENTS] -= 1
                return ST_XBFULL
            XB[n_xb, XB_T] = t
            XB[n_xb, XB_ID] = i
            XB[n_xb, XB_X] = S[i, X]
            XB[n_xb, XB_Y] = S[i, Y]
            XB[n_xb, XB_VX] = S[i, VX]
            XB[n_xb, XB_VY] = S[i, VY]
            C[C_XB] = n_xb + 1
            C[C_EXITS] += 1
            cell_remove(I, cell_n, cell_m, i)
            I[i, CELL] = -1
            I[i, ACTIVE] = 0
            I[i, CNT] += 1
            EVT[i] = INF
            EVK[i] = EV_NONE
            heap_update(heap, hpos, EVT, i)
            if C[C_EXITS] >= stop_exits:
                return ST_EXITS
        elif k == EV_RECHECK or k == EV_NONE:
            C[C_RECHECK] += 1
            predict(i, t, S, I, EVT, EVK, EVC, heap, hpos, cell_n, cell_m, P, IP)
        else:
            col = collide_wall(S, I, i, t, k, P, IP, C, F)
            predict(i, t, S, I, EVT, EVK, EVC, heap, hpos, cell_n, cell_m, P, IP)
            if col:
                return ST_COLLAPSE


# ---- observables at a time ---------------------------------------------------------
@njit(cache=True)
def state_at(S, I, t, g, out):
    """out (N, 4): x, y, vx, vy of every disk at time t (an inactive disk:
    where it was taken out of play, at rest)."""
    for i in range(S.shape[0]):
        if I[i, ACTIVE] == 0:
            out[i, 0] = S[i, X]
            out[i, 1] = S[i, Y]
            out[i, 2] = 0.0
            out[i, 3] = 0.0
            continue
        dt = t - S[i, T0]
        out[i, 0] = S[i, X] + S[i, VX] * dt
        out[i, 1] = S[i, Y] + (S[i, VY] - 0.5 * g * dt) * dt
        out[i, 2] = S[i, VX]
        out[i, 3] = S[i, VY] - g * dt


@njit(cache=True)
def sync_all(S, I, t, g):
    """Bring every active disk's stored state to time t (changes no
    trajectory, so no event)."""
    for i in range(S.shape[0]):
        if I[i, ACTIVE] != 0:
            advance_disk(S, i, t, g)


@njit(cache=True)
def max_pair_overlap(S, I, cell_n, cell_m, P, IP, t):
    """Largest sigma_ij - d_ij over neighbouring pairs of active disks at
    time t [L] (-inf if no pair is within the 3 x 3 cells)."""
    g = P[P_G]
    nx = IP[IP_NX]
    ny = IP[IP_NY]
    periodic = IP[IP_PERIODIC] != 0
    n = S.shape[0]
    pos = np.empty((n, 2))
    for i in range(n):
        dt = t - S[i, T0]
        pos[i, 0] = S[i, X] + S[i, VX] * dt
        pos[i, 1] = S[i, Y] + (S[i, VY] - 0.5 * g * dt) * dt
    worst = -INF
    for i in range(n):
        if I[i, ACTIVE] == 0:
            continue
        c = I[i, CELL]
        cx = c % nx
        cy = c // nx
        for ddy in range(-1, 2):
            yy = cy + ddy
            if yy < 0 or yy >= ny:
                if not periodic:
                    continue
                yy = (yy + ny) % ny
            for ddx in range(-1, 2):
                xx = cx + ddx
                if xx < 0 or xx >= nx:
                    if not periodic:
                        continue
                    xx = (xx + nx) % nx
                cc = yy * nx + xx
                for k in range(cell_n[cc]):
                    j = cell_m[cc, k]
                    if j <= i:
                        continue
                    dx = pos[i, 0] - pos[j, 0]
                    dy = pos[i, 1] - pos[j, 1]
                    if periodic:
                        dx = _min_image(dx, P[P_LX])
                        dy = _min_image(dy, P[P_LY])
                    ov = S[i, RAD] + S[j, RAD] - math.sqrt(dx * dx + dy * dy)
                    if ov > worst:
                        worst = ov
    return worst
