"""An independent, reduced implementation of docs/MODEL.md: a test-data generator.

Written from the specification (docs/MODEL.md: equations, signs, chosen values) and
the scenario files only; it shares no code with the C++ plant. Its simplifications
differ on purpose from the project's (README.md beside this file lists them):

- rigid crankshaft: the engine and the flywheel/primary disk are one body (J = Je + Jc1);
- quasi-static clutch piston (massless: viscous and seal friction balance the forces) and a compliant plate contact;
- massless valve spools (first order: bv xv' = forces), penalty stroke stops;
- merged chamber pairs: each outer chamber and its inner chamber are one pressure
  (the printed goa equalises them in ~10 ns);
- compliant (penalty) contacts and a compliant hold of the gear automaton in place
  of unilateral constraints;
- its own event logic for the clutch lock and the synchroniser, located by
  scipy.integrate.solve_ivp (Radau) events, integrated segment by segment between the
  input tables' breakpoints.

Effects are added in its own way (effects dict): engine_delay [s], valve_deadtime [s],
clutch_mu_slip_slope [s/rad], seal_friction_force [N], sync_mu_factor [-].
"""

import math

import numpy as np
import yaml
from scipy.integrate import solve_ivp

# Nominal values of docs/MODEL.md (sections 1-5), SI units.
NOMINAL = {
    # section 1: shafts
    "Je": 0.159, "Jc1": 0.0159, "Jc2": 0.0159, "Jg1": 0.039, "Jg2": 0.039, "Jw": 193.0,
    "kcg": 3200.0, "kgw": 16000.0, "bcg": 4.0, "bgw": 90.0, "bg": 0.012,
    # section 2: clutch friction TcM = mu ns Rm nc
    "mu_c": 0.30, "ns": 2.0, "Rm": 0.12,
    # section 3: clutch actuator
    "Acp": 665e-6, "fc0": 8000.0, "kc": 4.0e5, "mc2": 6.0, "bc1": 900.0, "bc1_seal": 30.0, "bc2": 2000.0,
    "fcb1": 6.0e5, "fcb2": -6.0e7, "fcb3": 2.5e9, "cr0": 4.0, "cr1": 20.0, "xc1_max": 12e-3,
    # section 4.1: valve
    "kv": 2700.0, "fv0": -3.33, "ps": 50e5, "kf": 9.0, "xvd": 8.5e-4, "xvf": 9.0e-4,
    "cd": 0.6, "cdb": 0.32, "no": 2.0, "Ac": 2.63e-6, "Ac0": 2.99e-6, "Vc0": 1.66e-4,
    "Aoc": 7.85e-7, "noc": 4.0, "cdoc": 0.6, "w": 3e-3, "bv": 30.0, "xv_lim": 1.5e-3,
    # section 4.2: pipeline and oil
    "lp": 0.7, "Apl": 3.16e-5, "rp": 3.175e-3, "beta_p": 52e6, "rho": 846.0, "nu": 51e-6,
    "beta": 600e6,
    # section 4.3: actuator
    "V0": 6.45e-6, "Vi0": 1.86e-6, "A": 5.54e-4, "Ai": 2.1e-4, "Ap": 2.1e-4, "At": 4.76e-4,
    "Ati": 1.32e-4, "mp": 0.326, "mt": 0.062, "bvp": 4500.0, "bvk": 900.0, "x_end": 12.2e-3,
    # section 5: automaton
    "xD": 6.4e-3, "xS": 4.8e-3, "kgD": 10.0, "kgS": 0.15,
    "r1": 3.286, "r2": 2.158, "r3": 1.609, "r4": 1.269, "r5": 1.034, "r6": 0.848,
}

# Numerical choices of this generator (not parameters of the unit: never drawn).
K_STOP = 1e8  # N/m, piston/tappet penalty contacts
C_STOP = 2e3  # N s/m
K_HOLD = 1e8  # N/m, the automaton's hold at xD / xS
C_HOLD = 1.2e4  # N s/m, about critical on piston + tappet
K_PLATE = 1e9  # N/m, plate on the disks
C_PLATE = 1e5  # N s/m
K_SPOOL = 1e6  # N/m, spool stroke stops
K_HOME = 1e8  # N/m, clutch piston travel stops
DP_LAM = 1e3  # Pa, laminar blend of the orifice law
P_VAPOUR = -0.99e5  # Pa
HOLD_RELEASE = 0.5  # N, a reversed hold force beyond this releases the hold

EFFECTS_OFF = {"engine_delay": 0.0, "valve_deadtime": 0.0, "clutch_mu_slip_slope": 0.0,
               "seal_friction_force": 0.0, "sync_mu_factor": 1.0}

# Vehicle channels: (name, unit, sigma, quantum) as the sensor model's table.
SENSORS = [("omega_e", "rad/s", 0.3, 0.1), ("omega_g1", "rad/s", 0.3, 0.1),
           ("omega_w", "rad/s", 0.1, 0.05), ("x_c2", "m", 5e-6, 10e-3 / 4096),
           ("x_p", "m", 10e-6, 30e-3 / 4096)]
INPUT_UNITS = {"i_1": "A", "i_2": "A", "p_cp": "Pa", "T_e": "N·m"}


def perturbed(seed, spread=0.05, base=None):
    """Every parameter drawn uniformly within +-spread of nominal (own RNG, seeded)."""
    rng = np.random.default_rng(seed)
    base = dict(NOMINAL if base is None else base)
    return {k: v * (1.0 + spread * (2.0 * rng.random() - 1.0)) for k, v in base.items()}


class Table:
    """Piecewise-linear input, held constant outside its breakpoints."""

    def __init__(self, spec):
        if isinstance(spec, (int, float)):
            spec = [[0.0, float(spec)]]
        a = np.asarray(spec, dtype=float)
        self.t, self.v = a[:, 0], a[:, 1]

    def __call__(self, t):
        return float(np.interp(t, self.t, self.v))


class Scenario:
    def __init__(self, path):
        with open(path) as f:
            d = yaml.safe_load(f)
        self.name = d.get("name", path)
        self.duration = float(d["duration"])
        ini = d["initial"]
        self.omega0 = float(ini["engine_speed_rpm"]) * math.pi / 30.0
        self.gear0 = int(ini["gear"])
        inp = d["inputs"]
        self.inputs = {k: Table(inp.get(k, 0.0)) for k in ("T_e", "T_w", "p_cp", "i_1", "i_2")}
        self.rank = Table(inp.get("rank", 1))


def smooth_sqrt(dp, rho):
    """Turbulent orifice law sign(dp) sqrt(2|dp|/rho), blended into a laminar one below DP_LAM."""
    return dp / (dp * dp + DP_LAM * DP_LAM) ** 0.25 * math.sqrt(2.0 / rho)


# State layout.
WE, WC2, THCG, WG1, WG2, THGW, WW, XC1, XC2, VC2 = range(10)
XV, PC, PU, Q, P = 0, 1, 2, 3, 4  # per valve circuit, offset VALVE[k]
VALVE = (10, 15)
XP, VP, X1, V1, X2, V2 = range(20, 26)
N = 26


class Model:
    """The reduced plant; modes: clutch ('L' or slipping sign), gear (state, side, gear)."""

    def __init__(self, scenario, params=None, effects=None):
        self.sc = scenario
        self.p = dict(NOMINAL if params is None else params)
        self.e = dict(EFFECTS_OFF)
        self.e.update(effects or {})
        p = self.p
        self.Jec = p["Je"] + p["Jc1"]
        C = p["lp"] * p["Apl"] / p["beta_p"]
        self.Chalf = C / 2.0
        L = p["rho"] * p["lp"] / p["Apl"]
        self.Lm = 8.0 / math.pi**2 * L
        self.R = 8.0 * p["rho"] * p["nu"] * p["lp"] / (p["Apl"] * p["rp"] ** 2)
        self.Vline = p["beta"] * self.Chalf  # the line's half capacitance as oil volume

    # ---- inputs with the input effects
    def inp(self, name, t):
        return self.sc.inputs[name](t)

    def Te(self, t):
        return self.sc.inputs["T_e"](max(0.0, t - self.e["engine_delay"]))

    def current(self, k, t):
        return self.sc.inputs["i_%d" % (k + 1)](max(0.0, t - self.e["valve_deadtime"]))

    def ratio(self, gear):
        return self.p["r%d" % gear]

    # ---- pieces
    def fcb(self, x):
        p = self.p
        x = min(max(x, 0.0), p["xc1_max"])
        return p["fcb1"] * x + p["fcb2"] * x * x + p["fcb3"] * x**3

    def piston_speed(self, f):
        """The massless clutch piston's speed v under net force f: bc1 v + fseal tanh(v/vs) = f."""
        b, fs, vs = self.p["bc1"], self.p["bc1_seal"], 1e-3
        v = (f - math.copysign(fs, f)) / b if abs(f) > fs else f / (b + fs / vs)
        for _ in range(30):  # Newton on a monotone function
            th = math.tanh(v / vs)
            r = b * v + fs * th - f
            v -= r / (b + fs / vs * (1.0 - th * th))
            if abs(r) < 1e-9 * (1.0 + abs(f)):
                break
        return v

    def plate_force(self, y):
        """Clamp load nc of the compliant plate contact (>= 0)."""
        pen = -y[XC2]
        if pen <= 0:
            return 0.0
        return max(0.0, K_PLATE * pen - C_PLATE * y[VC2])

    def tcm(self, y, slipping):
        p = self.p
        t = p["mu_c"] * p["ns"] * p["Rm"] * self.plate_force(y)
        if slipping:
            t *= max(0.0, 1.0 + self.e["clutch_mu_slip_slope"] * abs(y[WE] - y[WC2]))
        return t

    def shaft_torques(self, y):
        p = self.p
        tcg = p["kcg"] * y[THCG] + p["bcg"] * (y[WC2] - y[WG1])
        tgw = p["kgw"] * y[THGW] + p["bgw"] * (y[WG2] - y[WW])
        return tcg, tgw

    def tc_locked(self, t, y):
        tcg, _ = self.shaft_torques(y)
        return (self.p["Jc2"] * self.Te(t) + self.Jec * tcg) / (self.Jec + self.p["Jc2"])

    def tg_engaged(self, y, r):
        p = self.p
        tcg, tgw = self.shaft_torques(y)
        return p["Jg1"] * p["Jg2"] / (r * r * p["Jg1"] + p["Jg2"]) * (
            (tcg - p["bg"] * y[WG1]) / p["Jg1"] + r * tgw / p["Jg2"])

    def hold_force(self, y, gear_mode, static=False):
        """The compliant hold's force fg; `static`: its spring part only, what a rigid hold
        carries once the arrival's impulse has stopped the piston (the automaton tests it)."""
        state, side, gear, xh = gear_mode
        if state not in ("D", "S"):
            return 0.0
        return -K_HOLD * (y[XP] - xh) - (0.0 if static else C_HOLD * y[VP])

    def contacts(self, y):
        p = self.p
        xe = p["x_end"]

        def lam(pen, rate):
            return max(0.0, K_STOP * pen + C_STOP * rate) if pen > 0 else 0.0

        return (lam(y[X1] - y[XP], y[V1] - y[VP]),  # piston-tappet 1
                lam(y[XP] - y[X2], y[VP] - y[V2]),  # piston-tappet 2
                lam(y[X1], y[V1]),  # tappet 1 internal stop (x1 <= 0)
                lam(-y[X2], -y[V2]),  # tappet 2 internal stop (x2 >= 0)
                lam(-xe - y[X1], -y[V1]),  # tappet 1 external stop
                lam(y[X2] - xe, y[V2]))  # tappet 2 external stop

    def beta_eff(self, pr):
        b = self.p["beta"]
        s = (pr - P_VAPOUR) / 5e4
        return b if s >= 1 else b * max(1e-3, s)

    def gear_torques(self, y, gear_mode):
        state, side, gear, xh = gear_mode
        if state in ("E", "D"):
            r = self.ratio(gear)
            tg = self.tg_engaged(y, r)
            return tg, r * tg
        if state == "S":
            r = self.ratio(gear)
            fg = self.hold_force(y, gear_mode)
            tg1 = self.e["sync_mu_factor"] * self.p["kgS"] * abs(fg) * self.sync_sign
            return tg1, r * tg1
        return 0.0, 0.0

    # ---- the right-hand side
    def rhs(self, t, y, clutch, gear_mode):
        p = self.p
        d = np.zeros(N)
        te = self.Te(t)
        tw = self.inp("T_w", t)
        tcg, tgw = self.shaft_torques(y)
        if clutch == "L":
            tc = self.tc_locked(t, y)
        else:
            tc = clutch * self.tcm(y, True)
        tg1, tg2 = self.gear_torques(y, gear_mode)
        d[WE] = (te - tc) / self.Jec
        d[WC2] = (tc - tcg) / p["Jc2"]
        d[THCG] = y[WC2] - y[WG1]
        d[WG1] = (tcg - p["bg"] * y[WG1] - tg1) / p["Jg1"]
        d[WG2] = (tg2 - tgw) / p["Jg2"]
        d[THGW] = y[WG2] - y[WW]
        d[WW] = (tgw - tw) / p["Jw"]
        # clutch actuator: massless piston, plate with compliant contact
        xc1 = y[XC1]
        fstop = K_HOME * (max(0.0, -xc1) - max(0.0, xc1 - p["xc1_max"]))
        d[XC1] = self.piston_speed(p["Acp"] * self.inp("p_cp", t) - self.fcb(xc1) + fstop)
        lift = p["cr0"] * (1.0 + p["cr1"] * min(max(xc1, 0.0), p["xc1_max"])) * self.fcb(xc1) - p["fc0"]
        d[XC2] = y[VC2]
        d[VC2] = (lift - p["bc2"] * y[VC2] - p["kc"] * y[XC2] + self.plate_force(y)) / p["mc2"]
        # valves, lines and (merged) chambers
        rho = p["rho"]
        q_line = [0.0, 0.0]
        for k in (0, 1):
            o = VALVE[k]
            xv, pc, pu, q, pk = y[o + XV], y[o + PC], y[o + PU], y[o + Q], y[o + P]
            ad = p["w"] * max(0.0, p["xvd"] - xv)
            af = p["w"] * max(0.0, xv - p["xvf"])
            fb = 2.0 * p["no"] * p["cdb"] * (ad * pu - af * (p["ps"] - pu))
            lim = p["xv_lim"]
            fstop = K_SPOOL * (max(0.0, -lim - xv) - max(0.0, xv - lim))
            vv = (p["kf"] * abs(self.current(k, t)) - p["kv"] * xv + p["fv0"] + fb - p["Ac"] * pc + fstop) / p["bv"]
            qoc = p["noc"] * p["cdoc"] * p["Aoc"] * smooth_sqrt(pu - pc, rho)
            qu = p["no"] * p["cd"] * (af * smooth_sqrt(p["ps"] - pu, rho) - ad * smooth_sqrt(pu, rho))
            d[o + XV] = vv
            d[o + PC] = self.beta_eff(pc) / (p["Vc0"] - p["Ac0"] * xv) * (qoc + p["Ac0"] * vv)
            d[o + PU] = (qu - qoc - q) / self.Chalf * self.beta_eff(pu) / p["beta"]
            d[o + Q] = (pu - pk - self.R * q) / self.Lm
            q_line[k] = q
        xp, vp, x1, v1, x2, v2 = y[XP], y[VP], y[X1], y[V1], y[X2], y[V2]
        vol1 = p["V0"] + p["A"] * x1 + p["Vi0"] + p["Ai"] * (xp - x1) + self.Vline
        vol2 = p["V0"] - p["A"] * x2 + p["Vi0"] + p["Ai"] * (x2 - xp) + self.Vline
        p1, p2 = y[VALVE[0] + P], y[VALVE[1] + P]
        d[VALVE[0] + P] = self.beta_eff(p1) / vol1 * (q_line[0] - p["A"] * v1 - p["Ai"] * (vp - v1))
        d[VALVE[1] + P] = self.beta_eff(p2) / vol2 * (q_line[1] + p["A"] * v2 - p["Ai"] * (v2 - vp))
        l1p, l2p, l1i, l2i, l1e, l2e = self.contacts(y)
        fg = self.hold_force(y, gear_mode)
        fseal = self.e["seal_friction_force"] * math.tanh(vp / 1e-3)
        d[XP], d[X1], d[X2] = vp, v1, v2
        d[VP] = (p["Ap"] * (p1 - p2) - p["bvp"] * vp + l1p - l2p + fg - fseal) / p["mp"]
        d[V1] = ((p["At"] - p["Ati"]) * p1 - p["bvk"] * v1 - l1i + l1e - l1p) / p["mt"]
        d[V2] = ((p["Ati"] - p["At"]) * p2 - p["bvk"] * v2 - l2e + l2i + l2p) / p["mt"]
        return d

    # ---- the initial state: steady acceleration, gear engaged, clutch locked
    def initial_state(self):
        p, sc = self.p, self.sc
        r = self.ratio(sc.gear0)
        y = np.zeros(N)
        we = sc.omega0
        te, tw = self.Te(0.0), self.inp("T_w", 0.0)
        jin = self.Jec + p["Jc2"] + p["Jg1"]
        alpha = (te - p["bg"] * we - tw / r) / (jin + (p["Jg2"] + p["Jw"]) / r**2)
        tcg = te - (self.Jec + p["Jc2"]) * alpha
        tgw = tw + p["Jw"] * alpha / r
        y[WE] = y[WC2] = y[WG1] = we
        y[WG2] = y[WW] = we / r
        y[THCG] = tcg / p["kcg"]
        y[THGW] = tgw / p["kgw"]
        y[XC2] = -p["fc0"] / (p["kc"] + K_PLATE)
        for k in (0, 1):
            y[VALVE[k] + XV] = p["fv0"] / p["kv"]
        if sc.gear0 % 2 == 1:
            y[XP] = y[X1] = -p["x_end"]
        else:
            y[XP] = y[X2] = p["x_end"]
        return y


def _gear_side(gear):
    return 1 if gear % 2 == 1 else 2


class Run:
    """Integrates a Model over its scenario; records samples and events."""

    def __init__(self, model, dt=1e-3, rtol=1e-6):
        self.m = model
        self.dt = dt
        self.rtol = rtol
        self.events = []  # (time, subsystem, from, to)

    def breakpoints(self):
        m, sc = self.m, self.m.sc
        bp = set(sc.inputs["p_cp"].t) | set(sc.inputs["T_w"].t)
        bp |= {t + m.e["engine_delay"] for t in sc.inputs["T_e"].t}
        for k in ("i_1", "i_2"):
            bp |= {t + m.e["valve_deadtime"] for t in sc.inputs[k].t}
        return sorted(t for t in bp if 0.0 < t < sc.duration)

    # Gear modes: (state, side, gear, hold position); states E, D, N, S.
    def gear_name(self, g):
        state, side, gear, _ = g
        return {"E": "Engaged%d" % gear, "D": "Disengagement%d" % gear, "N": "Neutral",
                "S": "Synchro%d" % gear}[state]

    def event_functions(self, clutch, g):
        m, p = self.m, self.m.p
        fs = []  # (function, direction, label)
        if clutch == "L":
            fs.append((lambda t, y: abs(m.tc_locked(t, y)) - m.tcm(y, False), 1, "breakaway"))
        else:
            fs.append((lambda t, y: y[WE] - y[WC2], -clutch, "slip_zero"))
        state, side, gear, xh = g
        if state == "E":
            if side == 1:
                fs.append((lambda t, y: y[XP] + p["xD"], 1, "reach_xD"))
            else:
                fs.append((lambda t, y: y[XP] - p["xD"], -1, "reach_xD"))
        elif state == "D":
            r = m.ratio(gear)
            fs.append((lambda t, y: abs(m.hold_force(y, g, True)) - p["kgD"] * abs(m.tg_engaged(y, r)), 1, "pull_out"))
            fs.append(self._reversal(g))
        elif state == "N":
            fs.append((lambda t, y: y[XP] - p["xS"], 1, "reach_xS2"))
            fs.append((lambda t, y: y[XP] + p["xS"], -1, "reach_xS1"))
        elif state == "S":
            r = m.ratio(gear)
            fs.append((lambda t, y: y[WG1] - r * y[WG2], -m.sync_sign, "synced"))
            fs.append(self._reversal(g))
        return fs

    def _reversal(self, g):
        m = self.m
        # The hold's normal sign: a piston pushed right (out of gear 1, or into gear 2) is held by fg < 0.
        pushed_right = (g[0] == "D") == (g[1] == 1)
        s = -1.0 if pushed_right else 1.0
        return (lambda t, y: -s * m.hold_force(y, g, True) - HOLD_RELEASE, 1, "reversed")

    def transition(self, t, y, clutch, g, label):
        """The mode after event `label`; logs the changes."""
        m, p = self.m, self.m.p
        state, side, gear, xh = g
        newc, newg = clutch, g
        if label == "breakaway":
            newc = 1 if m.tc_locked(t, y) >= 0 else -1
        elif label == "slip_zero":
            newc = "L" if abs(m.tc_locked(t, y)) <= (1 - 1e-3) * m.tcm(y, False) else -clutch
        elif label == "reach_xD":
            newg = ("D", side, gear, -p["xD"] if side == 1 else p["xD"])
        elif label == "pull_out":
            newg = ("N", 0, 0, 0.0)
        elif label == "reversed":
            newg = ("E", side, gear, 0.0) if state == "D" else ("N", 0, 0, 0.0)
        elif label in ("reach_xS1", "reach_xS2"):
            s = 1 if label == "reach_xS1" else 2
            rank = int(round(m.sc.rank(t)))
            ng = 2 * rank - 1 if s == 1 else 2 * rank
            newg = ("S", s, ng, -p["xS"] if s == 1 else p["xS"])
            slip = y[WG1] - m.ratio(ng) * y[WG2]
            m.sync_sign = 1.0 if slip >= 0 else -1.0
        elif label == "synced":
            newg = ("E", side, gear, 0.0)
        if newc != clutch:
            nm = lambda c: "locked" if c == "L" else "slipping"
            if nm(newc) != nm(clutch):
                self.events.append((t, "clutch", nm(clutch), nm(newc)))
        if newg != g:
            self.events.append((t, "gearbox", self.gear_name(g), self.gear_name(newg)))
        return newc, newg

    def run(self):
        m, sc = self.m, self.m.sc
        y = m.initial_state()
        clutch = "L"
        g = ("E", _gear_side(sc.gear0), sc.gear0, 0.0)
        m.sync_sign = 1.0
        grid = np.arange(0.0, sc.duration + 1e-9, self.dt)
        out = np.full((len(grid), N), np.nan)
        modes = [None] * len(grid)
        stops = self.breakpoints() + [sc.duration]
        t = 0.0
        nevents = 0
        for t_end in stops:
            while t < t_end - 1e-12:
                fs = self.event_functions(clutch, g)
                evs = []
                for f, direction, _ in fs:
                    ff = (lambda f: lambda tt, yy: f(tt, yy))(f)
                    ff.terminal, ff.direction = True, direction
                    evs.append(ff)
                sol = solve_ivp(lambda tt, yy: m.rhs(tt, yy, clutch, g), (t, t_end), y, method="Radau",
                                rtol=self.rtol, atol=self._atol(), events=evs, dense_output=True,
                                max_step=1e-3, first_step=1e-7)
                if sol.status < 0:
                    raise RuntimeError("integration failed at t = %g: %s" % (t, sol.message))
                t1 = sol.t[-1]
                sel = (grid >= t - 1e-12) & (grid <= t1 + 1e-12)
                if sel.any():
                    out[sel] = sol.sol(grid[sel]).T
                    for i in np.nonzero(sel)[0]:
                        modes[i] = (clutch, g)
                y = sol.y[:, -1].copy()
                t = t1
                if sol.status == 1:
                    for i, te in enumerate(sol.t_events):
                        if len(te):
                            y = sol.y_events[i][0].copy()
                            clutch, g = self.transition(te[0], y, clutch, g, fs[i][2])
                            break
                    nevents += 1
                    if nevents > 500:
                        raise RuntimeError("chattering: more than 500 mode changes")
                    # a state entered with its exit condition met is left at once
                    for _ in range(4):
                        fired = [f for f, direction, lab in self.event_functions(clutch, g)
                                 if lab in ("pull_out", "synced") and f(t, y) >= 0]
                        if not fired:
                            break
                        lab = [lab for f, direction, lab in self.event_functions(clutch, g)
                               if lab in ("pull_out", "synced") and f(t, y) >= 0][0]
                        if lab == "synced":
                            break  # the slip sign decides: the event handles it
                        clutch, g = self.transition(t, y, clutch, g, lab)
        self.grid, self.states, self.modes = grid, out, modes
        return self

    def _atol(self):
        a = np.full(N, 1e-6)
        a[[THCG, THGW]] = 1e-8
        a[[XC1, XC2, XP, X1, X2]] = 1e-9
        a[[VC2, VP, V1, V2]] = 1e-6
        for k in (0, 1):
            o = VALVE[k]
            a[o + XV] = 1e-9
            a[[o + PC, o + PU, o + P]] = 1.0
            a[o + Q] = 1e-9
        return a

    # ---- outputs
    def signal(self, name):
        s = self.states
        if name == "x_c2":
            return np.maximum(s[:, XC2], 0.0)
        idx = {"omega_e": WE, "omega_c2": WC2, "omega_g1": WG1, "omega_g2": WG2, "omega_w": WW,
               "x_p": XP, "x_1": X1, "x_2": X2, "x_c1": XC1, "p_1": VALVE[0] + P, "p_2": VALVE[1] + P,
               "p_u1": VALVE[0] + PU, "p_u2": VALVE[1] + PU}[name]
        return s[:, idx]

    def event_time(self, subsystem, frm, to):
        for t, s, a, b in self.events:
            if s == subsystem and a == frm and b == to:
                return t
        return None


def simulate(scenario_path, params=None, effects=None, dt=1e-3):
    return Run(Model(Scenario(scenario_path), params, effects), dt=dt).run()


def record(run, noise_seed=None):
    """(header, rows, sidecar dict) of a vehicle record of `run` in the measured-data format."""
    rng = np.random.default_rng(noise_seed) if noise_seed is not None else None
    cols, sidecar = [run.grid], {}
    names = ["time"]
    for name, unit, sigma, quantum in SENSORS:
        v = run.signal(name).copy()
        if rng is not None:
            v = v + sigma * rng.standard_normal(len(v))
            v = quantum * np.round(v / quantum)
        cols.append(v)
        names.append(name)
        sidecar[name] = {"unit": unit, "sigma": math.sqrt(sigma**2 + quantum**2 / 12.0) if rng is not None else 0.0}
    sc = run.m.sc
    for name in ("i_1", "i_2", "p_cp", "T_e"):  # as commanded: the table, undelayed, noise-free
        cols.append(np.array([sc.inputs[name](t) for t in run.grid]))
        names.append(name)
        sidecar[name] = {"unit": INPUT_UNITS[name], "sigma": 0.0}
    return names, np.column_stack(cols), sidecar


def write_record(run, csv_path, noise_seed=None, source=""):
    import os

    names, rows, sidecar = record(run, noise_seed)
    meta = csv_path[:-4] + ".meta.yaml" if csv_path.endswith(".csv") else csv_path + ".meta.yaml"
    lines = [",".join(names)] + [",".join("%.10g" % v for v in r) for r in rows]
    side = ["source: \"%s\"" % source, "sample_time: %.10g" % run.dt, "channels:"]
    for name in names[1:]:
        side.append("  %s: {unit: %s, sigma: %.17g}" % (name, sidecar[name]["unit"], sidecar[name]["sigma"]))
    for path, text in ((csv_path, "\n".join(lines) + "\n"), (meta, "\n".join(side) + "\n")):
        tmp = path + ".tmp"
        with open(tmp, "w") as f:
            f.write(text)
        os.replace(tmp, path)
    return csv_path, meta
