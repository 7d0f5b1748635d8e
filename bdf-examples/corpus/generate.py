#!/usr/bin/env python3
"""Writes the corpus decks of bdf-examples/corpus/ and their expectations (expected.json).

The expectations are computed here, independently of flexrom: card counts are the cards this
script writes; mass and CG follow flexrom's mass model (CONM2 at grid + offset, beams with a
continuous rho A + NSM along the axis; shells, solids, CONM1/CMASS and the like are not
modelled and carry no mass), with section areas from the MSC/NX PBARL area formulas written
out below. Run from the repository root: `python3 bdf-examples/corpus/generate.py`. When
pyNastran is installed, each deck is also read with `read_bdf(xref=False)` and its card counts
compared (recorded per deck as `pynastran`).
"""
import json
import math
import os
from collections import Counter

HERE = os.path.dirname(os.path.abspath(__file__))

# Section areas of the PBARL/PBEAML library from the dimensions (MSC/NX documentation).
AREA = {
    "ROD": lambda d: math.pi * d[0] ** 2,
    "TUBE": lambda d: math.pi * (d[0] ** 2 - d[1] ** 2),
    "TUBE2": lambda d: math.pi * (d[0] ** 2 - (d[0] - d[1]) ** 2),
    "I": lambda d: d[2] * d[5] + d[1] * d[4] + (d[0] - d[4] - d[5]) * d[3],
    "I1": lambda d: d[1] * d[2] + (d[3] - d[2]) * (d[0] + d[1]),
    "CHAN": lambda d: 2 * d[0] * d[3] + (d[1] - 2 * d[3]) * d[2],
    "CHAN1": lambda d: d[1] * d[2] + (d[3] - d[2]) * (d[0] + d[1]),
    "CHAN2": lambda d: 2 * d[0] * d[2] + (d[3] - 2 * d[0]) * d[1],
    "T": lambda d: d[0] * d[2] + (d[1] - d[2]) * d[3],
    "T1": lambda d: d[0] * d[2] + d[1] * d[3],
    "T2": lambda d: d[0] * d[2] + (d[1] - d[2]) * d[3],
    "BOX": lambda d: 2 * d[0] * d[2] + 2 * (d[1] - 2 * d[2]) * d[3],
    "BOX1": lambda d: d[1] * d[5] + d[1] * d[4] + (d[0] - d[4] - d[5]) * (d[2] + d[3]),
    "BAR": lambda d: d[0] * d[1],
    "CROSS": lambda d: d[1] * d[2] + d[0] * d[3],
    "H": lambda d: d[1] * d[2] + d[0] * d[3],
    "Z": lambda d: d[1] * d[2] + (d[3] - d[2]) * (d[0] + d[1]),
    "HEXA": lambda d: (d[1] - 2 * d[0]) * d[2] + d[2] * d[0],
    "HAT": lambda d: d[1] * d[2] + 2 * (d[0] - d[1]) * d[1] + 2 * d[1] * d[3],
    "HAT1": lambda d: d[0] * d[4] + d[2] * d[3] + (d[0] - d[2]) * d[3] + 2 * (d[1] - d[4] - d[3]) * d[3],
    "DBOX": lambda d: (d[1] * d[2] - (d[1] - d[6] - d[7]) * (d[2] - (0.5 * d[4] + d[3])))
    + ((d[0] - d[2]) * d[1] - (d[1] - (d[8] + d[9])) * (d[0] - d[2] - 0.5 * d[4] - d[5])),
    "L": lambda d: d[0] * d[2] + (d[1] - d[2]) * d[3],
}
DIMS = {
    "ROD": [0.02], "TUBE": [0.03, 0.022], "TUBE2": [0.03, 0.008],
    "I": [0.2, 0.12, 0.08, 0.008, 0.014, 0.01], "I1": [0.09, 0.006, 0.15, 0.18],
    "CHAN": [0.06, 0.15, 0.006, 0.01], "CHAN1": [0.05, 0.007, 0.13, 0.15],
    "CHAN2": [0.008, 0.01, 0.07, 0.12], "T": [0.1, 0.12, 0.012, 0.008],
    "T1": [0.1, 0.08, 0.01, 0.006], "T2": [0.1, 0.12, 0.012, 0.008],
    "BOX": [0.08, 0.12, 0.006, 0.004], "BOX1": [0.08, 0.12, 0.006, 0.008, 0.004, 0.005],
    "BAR": [0.03, 0.05], "CROSS": [0.1, 0.01, 0.12, 0.008], "H": [0.08, 0.02, 0.12, 0.006],
    "Z": [0.05, 0.006, 0.13, 0.15], "HEXA": [0.02, 0.1, 0.06],
    "HAT": [0.06, 0.004, 0.08, 0.03], "HAT1": [0.14, 0.07, 0.08, 0.004, 0.006],
    "DBOX": [0.3, 0.1, 0.12, 0.006, 0.005, 0.007, 0.008, 0.009, 0.006, 0.005],
    "L": [0.08, 0.1, 0.008, 0.006],
}


def nreal(x):
    """A Nastran real of at most 8 characters for the values used here."""
    s = repr(float(x))
    if "e" in s or len(s) > 8:
        m, e = ("%.3e" % x).split("e")
        m = m.rstrip("0")
        s = m + ("-" if int(e) < 0 else "+") + str(abs(int(e)))
    return s


def parse_real(s):
    s = s.strip().upper().replace("D", "E")
    if "E" not in s:
        for k in range(len(s) - 1, 0, -1):
            if s[k] in "+-" and s[k - 1] != "E":
                s = s[:k] + "E" + s[k:]
                break
    return float(s)


class Deck:
    """Cards in one style; counts and mass items kept as they are written."""

    def __init__(self, style="small"):
        self.style = style
        self.lines = []
        self.counts = Counter()
        self.grids = {}
        self.items = []  # (mass, position)
        self.files = {}

    def card(self, name, fields, style=None, count=True):
        style = style or self.style
        if count:
            self.counts[name] += 1
        f = ["" if v is None else (nreal(v) if isinstance(v, float) else str(v)) for v in fields]
        if style == "free":
            self.lines.append(",".join([name] + f))
        elif style == "large":
            rows = [f[i:i + 4] for i in range(0, max(len(f), 1), 4)]
            for k, r in enumerate(rows):
                head = (name + "*") if k == 0 else "*"
                self.lines.append(head.ljust(8) + "".join(x.rjust(16) for x in r))
        elif style == "tabs":
            rows = [f[i:i + 8] for i in range(0, max(len(f), 1), 8)]
            for k, r in enumerate(rows):
                self.lines.append((name if k == 0 else "") + "\t" + "\t".join(r))
        else:
            rows = [f[i:i + 8] for i in range(0, max(len(f), 1), 8)]
            for k, r in enumerate(rows):
                head = name if k == 0 else "+"
                line = head.ljust(8) + "".join(x.rjust(8) for x in r)
                if k + 1 < len(rows):
                    line = line.ljust(72) + "+"
                self.lines.append(line)

    def grid(self, gid, x, y=0.0, z=0.0, seid=None, style=None):
        self.grids[gid] = (x, y, z)
        self.card("GRID", [gid, None, float(x), float(y), float(z)] + ([None, None, seid] if seid else []), style)

    def conm2(self, eid, g, m, off=(0.0, 0.0, 0.0), style=None):
        self.card("CONM2", [eid, g, None, float(m)] + [float(o) for o in off], style)
        p = self.grids[g]
        self.items.append((parse_real(nreal(m)), tuple(p[k] + off[k] for k in range(3))))

    def beam_mass(self, ga, gb, mpl):
        a, b = self.grids[ga], self.grids[gb]
        length = math.dist(a, b)
        self.items.append((mpl * length, tuple((a[k] + b[k]) / 2 for k in range(3))))

    def comment(self, text):
        self.lines.append("$ " + text)

    def expectations(self):
        m = sum(i[0] for i in self.items)
        cg = [sum(i[0] * i[1][k] for i in self.items) / m if m > 0 else 0.0 for k in range(3)]
        return dict(self.counts), m, cg


def chain(d, n, card="CBEAM", pid=1, first=1, style=None, y=0.0):
    """Grids first..first+n along x at y, and n beams between them."""
    for k in range(n + 1):
        d.grid(first + k, float(k), y, style=style)
    for k in range(n):
        d.card(card, [first + k, pid, first + k, first + k + 1, 0.0, 0.0, 1.0], style)


def mat_pbeam(d, a=1.0e-3, rho=2700.0, nsm=0.0, pid=1, card="PBEAM"):
    d.card("MAT1", [1, 7.0e10, None, 0.3, rho])
    if card == "PBEAM":
        d.card("PBEAM", [pid, 1, a, 1.0e-7, 1.0e-7, None, 2.0e-7, nsm])
    else:
        d.card("PBAR", [pid, 1, a, 1.0e-7, 1.0e-7, 2.0e-7, nsm])
    return rho * parse_real(nreal(a)) + parse_real(nreal(nsm))


def add_chain_mass(d, n, mpl, first=1):
    for k in range(n):
        d.beam_mass(first + k, first + k + 1, mpl)


DECKS = {}


def deck(name, origin):
    def wrap(f):
        DECKS[name] = (f, origin)
        return f
    return wrap


def beam_base(d, n=4, card="CBEAM", style=None):
    mpl = mat_pbeam(d, card="PBEAM" if card == "CBEAM" else "PBAR")
    chain(d, n, card, style=style)
    add_chain_mass(d, n, mpl)
    d.card("SPC1", [1, 123456, 1])


for style in ["small", "large", "free", "tabs"]:
    for card in ["CBEAM", "CBAR"]:
        def f(d, card=card):
            beam_base(d, 6, card)
            d.conm2(100, 7, 2.5, (0.0, 0.1, 0.0))
        deck(f"beam_{card.lower()}_{style}", f"flexrom-style cantilever, {style} field")(f)

for ty, dims in DIMS.items():
    for card in ["PBARL", "PBEAML"]:
        def f(d, ty=ty, dims=dims, card=card):
            d.card("MAT1", [1, 7.0e10, None, 0.3, 2700.0])
            elem = "CBAR" if card == "PBARL" else "CBEAM"
            d.card(card, [1, 1, None, ty, None, None, None, None] + [float(x) for x in dims] + [0.5])
            chain(d, 3, elem)
            area = AREA[ty]([parse_real(nreal(x)) for x in dims])
            add_chain_mass(d, 3, 2700.0 * area + 0.5)
            d.card("SPC1", [1, 123456, 1])
        deck(f"section_{card.lower()}_{ty.lower()}", f"{card} {ty} section library")(f)


@deck("shell_stiffened_panel", "shell panel with a beam stiffener (MSC tutorial style)")
def _(d):
    mpl = mat_pbeam(d)
    for j in range(3):
        for i in range(4):
            d.grid(10 * j + i + 1, float(i), float(j) * 0.5)
    d.card("PSHELL", [2, 1, 0.002, 1, None, 1])
    for j in range(2):
        for i in range(3):
            g = 10 * j + i + 1
            d.card("CQUAD4", [100 + 10 * j + i, 2, g, g + 1, g + 11, g + 10])
    for i in range(3):
        d.card("CBEAM", [i + 1, 1, 11 + i, 12 + i, 0.0, 0.0, 1.0])
        d.beam_mass(11 + i, 12 + i, mpl)
    d.card("SPC1", [1, 123456, 1, 11, 21])
    d.card("PLOAD4", [5, 100, -1000.0])


@deck("shell_tria_mixed", "CTRIA3/CQUAD4 with CBAR edge members, PCOMP laminate")
def _(d):
    mpl = mat_pbeam(d, card="PBAR")
    for i in range(4):
        d.grid(i + 1, float(i))
        d.grid(i + 11, float(i), 1.0)
    d.card("PCOMP", [3, None, None, None, None, None, None, None, 1, 0.001, 0.0, "YES", 1, 0.001, 90.0, "YES"])
    d.card("CTRIA3", [50, 3, 1, 2, 12])
    d.card("CTRIA3", [51, 3, 1, 12, 11])
    d.card("CQUAD4", [52, 3, 2, 3, 13, 12])
    for i in range(3):
        d.card("CBAR", [i + 1, 1, i + 1, i + 2, 0.0, 0.0, 1.0])
        d.beam_mass(i + 1, i + 2, mpl)
    d.conm2(90, 14, 0.75)


@deck("solid_block_with_beam", "CHEXA/CPENTA/CTETRA solid with PSOLID and a beam outrigger")
def _(d):
    mpl = mat_pbeam(d)
    pts = [(0, 0, 0), (1, 0, 0), (1, 1, 0), (0, 1, 0), (0, 0, 1), (1, 0, 1), (1, 1, 1), (0, 1, 1)]
    for k, p in enumerate(pts):
        d.grid(k + 1, float(p[0]), float(p[1]), float(p[2]))
    d.grid(9, 2.0, 0.0, 0.0)
    d.grid(10, 3.0, 0.0, 0.0)
    d.card("PSOLID", [4, 1])
    d.card("CHEXA", [200, 4, 1, 2, 3, 4, 5, 6, 7, 8])
    d.card("CTETRA", [201, 4, 2, 3, 6, 9])
    d.card("CPENTA", [202, 4, 1, 2, 4, 5, 6, 8])
    for e, (a, b) in enumerate([(2, 9), (9, 10)]):
        d.card("CBEAM", [e + 1, 1, a, b, 0.0, 0.0, 1.0])
        d.beam_mass(a, b, mpl)
    d.card("SPC1", [1, 123, 1, 4, 5, 8])


@deck("aero_static_wing", "static aeroelastic wing: CAERO1, PAERO1, SPLINE1, SET1, AEROS, TRIM")
def _(d):
    beam_base(d, 5)
    d.card("AEROS", [0, 0, 1.0, 10.0, 5.0])
    d.card("AERO", [0, 60.0, 1.0, 1.225])
    d.card("PAERO1", [1000])
    d.card("CAERO1", [1001, 1000, 0, 4, 2, None, None, 1, -0.5, 0.0, 0.0, 1.0, -0.5, 5.0, 0.0, 1.0])
    d.card("SET1", [10, 1, "THRU", 6])
    d.card("SPLINE1", [2001, 1001, 1001, 1008, 10])
    d.card("AESTAT", [501, "ANGLEA"])
    d.card("TRIM", [1, 0.3, 5000.0, "ANGLEA", 0.05])
    d.conm2(50, 6, 1.25, (0.1, 0.0, 0.0))


@deck("aero_flutter", "flutter deck: MKAERO1, FLUTTER, FLFACT, EIGRL, CAERO1 with AEFACT")
def _(d):
    beam_base(d, 4)
    d.card("AERO", [0, None, 1.0, 1.225])
    d.card("PAERO1", [1000])
    d.card("AEFACT", [90, 0.0, 0.25, 0.5, 1.0])
    d.card("CAERO1", [1001, 1000, None, 4, None, None, 90, 1, 0.0, 0.0, 0.0, 1.0, 0.0, 4.0, 0.0, 1.0])
    d.card("SPLINE2", [2001, 1001, 1001, 1008, 10, 0.0, 1.0])
    d.card("SET1", [10, 1, 2, 3, 4, 5])
    d.card("MKAERO1", [0.0, None, None, None, None, None, None, None, 0.1, 0.5, 1.0])
    d.card("FLFACT", [1, 1.0])
    d.card("FLFACT", [2, 0.0])
    d.card("FLFACT", [3, 10.0, 20.0, 30.0])
    d.card("FLUTTER", [30, "PK", 1, 2, 3])
    d.card("EIGRL", [10, None, None, 6])


@deck("superelement_seid_grids", "grids of superelement 2 (GRID SEID) beside the residual beam")
def _(d):
    beam_base(d, 3)
    d.grid(50, 0.0, 1.0, seid=2)
    d.grid(51, 1.0, 1.0, seid=2)
    d.card("SESET", [2, 50, 51])


@deck("superelement_parts", "residual + BEGIN SUPER part sections (MSC part superelements)")
def _(d):
    beam_base(d, 3)
    d.conm2(20, 4, 3.0)
    d.part_lines = ["BEGIN SUPER = 10", "GRID,500,,0.,0.,0.", "GRID,501,,1.,0.,0.",
                    "CBAR,500,1,500,501,0.,0.,1.", "BEGIN BULK SUPER=11", "GRID,600,,0.,1.,0."]


@deck("deqatn_dresp2", "optimization deck: DESVAR, DVPREL1, DRESP1, DRESP2 and DEQATN text cards")
def _(d):
    beam_base(d, 3)
    d.card("DESVAR", [1, "AREA", 1.0e-3, 1.0e-4, 1.0e-2])
    d.card("DVPREL1", [10, "PBEAM", 1, "A", None, None, None, None, 1, 1.0])
    d.card("DRESP1", [20, "W", "WEIGHT"])
    d.lines.append("DEQATN  100     F(A,B) = A*B +")
    d.lines.append("                SIN(A)**2")
    d.lines.append("DEQATN,101,G(X)=X**2")
    d.counts["DEQATN"] += 2
    d.card("DRESP2", [30, "CON", 100, None, None, None, None, None, "DESVAR", 1, "DRESP1", 20], style="free")


@deck("spcadd_spcd_mpc", "constraint sets by SPCADD, enforced SPCD, MPC and MPCADD, RBE3")
def _(d):
    beam_base(d, 4)
    d.card("SPC1", [2, 3, 5])
    d.card("SPCADD", [10, 1, 2])
    d.card("SPCD", [40, 5, 3, 0.01])
    d.card("MPC", [30, 4, 3, 1.0, 5, 3, -1.0])
    d.card("MPCADD", [31, 30])
    d.card("RBE3", [70, None, 3, 123456, 1.0, 123, 2, 4])


@deck("springs_bushes_masses", "CELAS2, CBUSH/PBUSH, CONM1, CMASS2, CDAMP2, PLOTEL on a beam")
def _(d):
    beam_base(d, 3)
    d.card("CELAS2", [80, 1000.0, 4, 3])
    d.card("PBUSH", [5, "K", 1.0e6, 1.0e6, 1.0e6])
    d.card("CBUSH", [81, 5, 3, 4, None, None, None, 0])
    d.card("CONM1", [82, 2, None, 1.0])
    d.card("CMASS2", [83, 0.5, 3, 1])
    d.card("CDAMP2", [84, 10.0, 4, 3])
    d.card("PLOTEL", [85, 1, 4])


@deck("conm2_shares_beam_ids", "X-HALE team style: CONM2 ids equal to CBEAM ids")
def _(d):
    beam_base(d, 4)
    for k in range(1, 5):
        d.conm2(k, k + 1, 0.25 * k, (0.0, 0.0, 0.05))


@deck("dynamics_tables", "frequency response: FREQ1, TABLED1, RLOAD1, DAREA, EIGRL, TSTEP")
def _(d):
    beam_base(d, 4)
    d.card("EIGRL", [1, None, 1000.0, 10])
    d.card("FREQ1", [2, 1.0, 1.0, 100])
    d.card("TABLED1", [3, None, None, None, None, None, None, None, 0.0, 1.0, 100.0, 1.0, "ENDT"])
    d.card("DAREA", [4, 5, 3, 1.0])
    d.card("RLOAD1", [5, 4, None, None, 3])
    d.card("TSTEP", [6, 100, 0.01, 1])
    d.card("EIGR", [7, "LAN", None, None, None, 5])


@deck("thermal_loads", "TEMP, TEMPD, MAT1 with expansion, PLOAD1 and FORCE1 on beams")
def _(d):
    beam_base(d, 4)
    d.card("TEMPD", [9, 20.0])
    d.card("TEMP", [9, 3, 80.0, 4, 90.0])
    d.card("PLOAD1", [11, 2, "FZ", "FR", 0.0, 10.0, 1.0, 10.0])
    d.card("FORCE1", [12, 5, 100.0, 4, 5])
    d.card("FORCE", [13, 5, None, 1.0, 0.0, 0.0, -1.0])
    d.card("LOAD", [14, 1.0, 1.0, 13, 1.0, 12])


@deck("coords_cylindrical", "CORD2C/CORD2S/CORD1R frames, a ring of grids given in CORD2C")
def _(d):
    mpl = mat_pbeam(d)
    d.card("CORD2C", [5, 0, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0, 1.0, 0.0, 0.0])
    d.card("CORD2S", [6, 0, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0, 1.0, 0.0, 0.0])
    for k in range(5):
        ang = 90.0 * k / 4
        d.grids[k + 1] = (math.cos(math.radians(ang)), math.sin(math.radians(ang)), 0.0)
        d.card("GRID", [k + 1, 5, 1.0, float(ang), 0.0])
    for k in range(4):
        d.card("CBEAM", [k + 1, 1, k + 1, k + 2, 0.0, 0.0, 1.0])
        d.beam_mass(k + 1, k + 2, mpl)
    d.conm2(30, 5, 2.0)


@deck("case_control_styles", "SUBCASE = N, SUBCASE N, SET lists, output requests, PARAM lines")
def _(d):
    beam_base(d, 4)
    d.card("FORCE", [7, 5, None, 10.0, 0.0, 0.0, -1.0])
    d.card("PARAM", ["POST", -1])
    d.card("PARAM", ["AUTOSPC", "YES"])
    d.case = ["SOL 101", "CEND", "TITLE = case control styles", "ECHO = NONE",
              "SET 1 = 1 THRU 5", "DISP(PLOT, SORT1) = ALL", "SUBCASE = 1", "  SPC = 1",
              "  LOAD = 7", "SUBCASE 2", "  LABEL = second", "  SPC = 1", "  LOAD = 7",
              "OUTPUT(POST)", "BEGIN BULK"]


@deck("stray_assignments", "pre-processor output with PART=ALL and ERRTOL= lines in the bulk")
def _(d):
    beam_base(d, 3)
    d.lines.insert(2, "PART=ALL")
    d.lines.append("ERRTOL = 1.0E-3")
    d.conm2(10, 4, 1.0)


@deck("include_tree", "INCLUDE of properties and masses, quoted path continued over two lines")
def _(d):
    sub = Deck()
    mpl = mat_pbeam(sub)
    d.files["include_tree_props.inc"] = sub
    d.lines.append("INCLUDE 'include_tree_props.inc'")
    chain(d, 4, "CBEAM")
    add_chain_mass(d, 4, mpl)
    m = Deck()
    m.grids = d.grids
    m.conm2(40, 5, 1.5, (0.0, 0.0, 0.2))
    d.items.extend(m.items)
    d.files["include_tree_masses.inc"] = m
    d.lines.append("INCLUDE 'include_tree_")
    d.lines.append("   masses.inc'")
    d.counts.update(sub.counts)
    d.counts.update(m.counts)


@deck("comments_and_columns", "comments after data, text past column 80, blank lines")
def _(d):
    beam_base(d, 3)
    d.lines = [line + "   $ trailing comment" if line.startswith("GRID") else line for line in d.lines]
    d.lines.insert(0, "$ header comment")
    d.lines.insert(1, "")
    d.lines.append("CONM2         10       4             1.0" + " " * 40 + "xx past 80")
    d.counts["CONM2"] += 1
    d.items.append((1.0, d.grids[4]))


def write_all():
    expected = {
        "_about": "Generated by bdf-examples/corpus/generate.py: card counts are the cards it "
        "writes, mass and CG computed by it from the card values (CONM2 at grid + offset, "
        "beams rho A + NSM over their length; shells, solids and other unmodelled elements carry "
        "no mass in flexrom). 'pynastran' records whether pyNastran 1.4.1 read_bdf(xref=False) "
        "gave the same card counts.",
        "decks": {},
    }
    try:
        from pyNastran.bdf.bdf import read_bdf
    except ImportError:
        read_bdf = None
    for name, (f, origin) in sorted(DECKS.items()):
        d = Deck(style=name.split("_")[-1] if name.startswith("beam_") else "small")
        d.case = None
        d.part_lines = []
        f(d)
        counts, mass, cg = d.expectations()
        path = os.path.join(HERE, name + ".bdf")
        with open(path, "w") as out:
            out.write(f"$ corpus/{name}.bdf -- {origin}\n")
            out.write("$ Expected card counts, mass and CG: corpus/expected.json (generate.py)\n")
            if d.case:
                out.write("\n".join(d.case) + "\n")
            out.write("\n".join(d.lines) + "\n")
            if d.part_lines:
                out.write("\n".join(d.part_lines) + "\n")
            out.write("ENDDATA\n")
        for fname, sub in d.files.items():
            with open(os.path.join(HERE, fname), "w") as out:
                out.write(f"$ included by corpus/{name}.bdf\n" + "\n".join(sub.lines) + "\n")
        entry = {"origin": origin, "cards": dict(sorted(counts.items())), "mass_kg": mass, "cg_m": cg}
        if read_bdf is not None:
            entry["pynastran"] = pynastran_check(read_bdf, path, counts, punch=not d.case)
        expected["decks"][name] = entry
    with open(os.path.join(HERE, "expected.json"), "w") as out:
        json.dump(expected, out, indent=1, sort_keys=True)
        out.write("\n")


def pynastran_check(read_bdf, path, counts, punch):
    cwd = os.getcwd()
    try:
        os.chdir(HERE)
        model = read_bdf(path, xref=False, punch=punch, debug=None)
        theirs = {k: v for k, v in model.card_count.items() if k not in ("ENDDATA",)}
        if theirs == counts:
            return "agrees"
        diff = {k: (counts.get(k), theirs.get(k)) for k in set(counts) | set(theirs) if counts.get(k) != theirs.get(k)}
        return "differs (ours, pyNastran): " + json.dumps(diff, sort_keys=True)
    except Exception as e:  # pyNastran refuses some decks: recorded, not fatal
        return "cannot read: " + str(e).splitlines()[0][:160]
    finally:
        os.chdir(cwd)


if __name__ == "__main__":
    write_all()
