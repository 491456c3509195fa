"""Published numbers the report compares with, each once, with its source.

Each entry is a `Ref`: the value, how the report writes it (`text`), the source and where in it, and for numbers
read from the thesis a verbatim `quote` of the sentence that states them (tests/analysis/test_literature.py
checks every quote against the thesis text, so a mistyped number fails). Clercx et al. (1999) are quoted as
the thesis reports them (chapter 5); Ghia et al. (1982) live in data/ghia1982_cavity.csv (validation.ghia_table).
Captions and tables take these numbers from here; none is typed into prose.
"""
from __future__ import annotations

from dataclasses import dataclass

THESIS = "M. Robinson, Turbulence and Viscous Mixing using SPH, PhD thesis, Monash University (2009)"
CLERCX = "H. J. H. Clercx, S. R. Maassen, G. J. F. van Heijst, Phys. Fluids 11, 611 (1999), as quoted by the thesis"
GHIA = "U. Ghia, K. N. Ghia, C. T. Shin, J. Comput. Phys. 48, 387 (1982), Tables I and II"
MORRIS = "J. P. Morris, P. J. Fox, Y. Zhu, J. Comput. Phys. 136, 214 (1997)"
TAYLOR_GREEN = "G. I. Taylor, A. E. Green, Proc. R. Soc. Lond. A 158, 499 (1937)"


@dataclass(frozen=True)
class Ref:
    value: object
    text: str
    source: str
    where: str
    quote: str = ""

    def __str__(self):
        return self.text


LITERATURE = {
    # ---------------------------------------------------------------- chapter 5: decaying turbulence
    "ch5_runs": Ref(12, "12", THESIS, "Sec. 5.4, Fig. 5.3",
                    "for 12 randomly initialised simulations"),
    "ch5_n": Ref(300, "300²", THESIS, "Sec. 5.2 (300 × 300 particles)", ""),
    "ch5_re": Ref(1500, "1500", THESIS, "Sec. 5.5", "For  $Re = 1500$"),
    "ch5_h": Ref(0.013, "0.013", THESIS, "Sec. 5.7, Fig. 5.8", "keep  $h$  constant at 0.013"),
    "ch5_strong": Ref(10, "10 of 12", THESIS, "Sec. 5.4",
                      "Of the 12 simulations, 10 of them show the rapid, spontaneous spin-up"),
    "ch5_none": Ref(2, "2 of 12", THESIS, "Sec. 5.4",
                    "The other 2 simulations show little or no spin-up"),
    "clercx_strong": Ref(8, "8 of 12", CLERCX, "thesis Sec. 5.4",
                         "Out of 12 simulations by Clercx et al., 8 showed a strong spin-up"),
    "clercx_weak": Ref(2, "2 of 12", CLERCX, "thesis Sec. 5.4", "2 a weak spin-up"),
    "clercx_none": Ref(2, "2 of 12", CLERCX, "thesis Sec. 5.4", "the final 2 showed no spin-up"),
    "ch5_L_level": Ref(0.6, "0.6", THESIS, "Sec. 5.4",
                       "they generally reach an angular momentum of  $\\tilde{L} = 0.6$  by  $t = 60$"),
    "ch5_t_L": Ref(60.0, "≈ 60", THESIS, "Sec. 5.4",
                   "they generally reach an angular momentum of  $\\tilde{L} = 0.6$  by  $t = 60$"),
    "clercx_t_L": Ref(100.0, "≈ 100", CLERCX, "thesis Sec. 5.4",
                      "typically reached 0.6 after about  $t = 100$"),
    "ch5_E_level": Ref(1e-3, "0.001", CLERCX, "thesis Sec. 5.5",
                       "decay from  $\\tilde{E} = 1$  to  $\\tilde{E} = 0.001$  over approximately 60 time units"),
    "clercx_t_E": Ref(60.0, "≈ 60", CLERCX, "thesis Sec. 5.5",
                      "decay from  $\\tilde{E} = 1$  to  $\\tilde{E} = 0.001$  over approximately 60 time units"),
    "ch5_t_E": Ref(60.0, "≈ 60", THESIS, "Sec. 5.5",
                   "over approximately 60 time units. This is consistent with the SPH results."),
    "clercx_p": Ref(-0.63, "−0.63", CLERCX, "thesis Sec. 5.6",
                    "was approximately  $t^{-0.63}$  from  $t \\approx 0.7$  to  $t \\approx 10$"),
    "ch5_p_early": Ref(None, "slightly shallower than −0.63", THESIS, "Sec. 5.6",
                       "The decay in  $\\langle k^2 \\rangle$  for the SPH simulation is slightly less than this"),
    "ch5_p_late": Ref(-0.5, "≈ −0.5", THESIS, "Sec. 5.6",
                      "The rate of decay for  $t > 20$  is approximately  $t^{-0.5}$"),
    "ch4_k_accurate": Ref(0.26, "k ≈ 80 = 0.26 N (N = 300, forced run at t ≈ 31)", THESIS, "Sec. 4.5, Fig. 4.4",
                          "up to a wavenumber of  $k \\approx 80 = 0.26N$"),
    # ---------------------------------------------------------------- Sec. 2.12: parallel scaling
    "scaling_n": Ref(700, "700 × 700", THESIS, "Sec. 2.12, Fig. 2.5", "used  $700 \\times 700$  particles"),
    "scaling_cpus": Ref(36, "36", THESIS, "Sec. 2.12, Fig. 2.5",
                        "with a speed-up that is close to linear right up to 36 CPUs"),
    "scaling_per_cpu": Ref(13600, "13,600", THESIS, "Sec. 2.12",
                           "This corresponds to approximately 13,600 particles per CPU"),
    # ---------------------------------------------------------------- validation references
    "taylor_green": Ref(None, "E(t) = E(0) exp(−16π²νt)", TAYLOR_GREEN, "the exact decaying solution", ""),
    "morris_series": Ref(None, "the start-up series solutions", MORRIS, "Sec. 4 (Couette and Poiseuille flow)", ""),
    "ghia": Ref(None, "centreline velocities at Re = 100 and 1000", GHIA, "analysis/data/ghia1982_cavity.csv", ""),
}


def ref(key):
    """The entry `key` of LITERATURE (KeyError names the missing key)."""
    return LITERATURE[key]


def text(key):
    return LITERATURE[key].text


def value(key):
    return LITERATURE[key].value
