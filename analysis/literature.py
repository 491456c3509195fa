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
MOLENAAR = "D. Molenaar, H. J. H. Clercx, G. J. F. van Heijst, Physica D 196, 329 (2004), as quoted by the thesis"
TRAN_BOWMAN = "C. V. Tran, J. C. Bowman, Phys. Rev. E 69, 036303 (2004), as quoted by the thesis"
RIVERA_ECKE = "M. K. Rivera, R. E. Ecke, Phys. Rev. Lett. 95, 194503 (2005), as quoted by the thesis"
MORRIS = "J. P. Morris, P. J. Fox, Y. Zhu, J. Comput. Phys. 136, 214 (1997)"
WELLS = "M. G. Wells, H. J. H. Clercx, G. J. F. van Heijst, J. Fluid Mech. 573, 339 (2007), as quoted by the thesis"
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
    # ---------------------------------------------------------------- chapter 3: the twin-cam mixer
    "ch3_particles": Ref(7995, "7995", THESIS, "Sec. 3.5.2",
                         "The SPH simulations shown in Figures 3.4 and 3.5 use 7995 particles (160 particles along the horizontal)"),
    "ch3_particles_240": Ref(18500, "18 500", THESIS, "Sec. 3.5.3", "18500 particles (240 particles across the horizontal)"),
    "ch3_particles_400": Ref(52000, "52 000", THESIS, "Sec. 3.5.3", "52000 particles (400 across the horizontal)"),
    "ch3_minutes_per_rev": Ref(22.0, "22 minutes per cam revolution on a single 3.2 GHz Pentium 4", THESIS, "Sec. 3.5.2",
                               "running the SPH simulations takes about 22 minutes per cam revolution on a single 3.2GHz Pentium 4 processor"),
    "ch3_rpm": Ref(0.5, "0.5 rpm", THESIS, "Sec. 3.5", "The counter-clockwise rotating cams are moving at 0.5 rpm"),
    "ch3_rho": Ref(1500.0, "1500 kg/m³", THESIS, "Sec. 3.5", "a density of 1500 kg/m<sup>3</sup>"),
    "ch3_mu_experiment": Ref(50.0, "50 Pa s", THESIS, "Sec. 3.5", "with a viscosity of 50 Pa s"),
    "ch3_mu": Ref(0.005, "0.005 Pa s", THESIS, "Sec. 3.5.1",
                  "The viscosity in these simulations was therefore reduced to 0.005 Pa s"),
    "ch3_mu_check": Ref(0.05, "0.05 Pa s", THESIS, "Sec. 3.5.1",
                        "The simulation has been run with higher viscosities up to 0.05 Pa s, demonstrating no distinguishable effect on the results"),
    "ch3_steps_per_rev": Ref(None, "4 × 10⁶ steps per revolution at 50 Pa s", THESIS, "Sec. 3.5.1, (3.5.2)",
                             "the SPH simulation would need  $4 \\times 10^6$  steps to allow the cams to move through one revolution"),
    "ch3_blob_split": Ref(None, "the blob splits along a line from the lower right tip of the left cam to the top of the right cam (a stable manifold)",
                          THESIS, "Sec. 3.5.2, Fig. 3.4",
                          "The motion of the cams divides the coloured blob into two segments along a line that is roughly diagonal from the lower right tip of the left cam to the top of the right cam"),
    "ch3_hook": Ref(None, "a hook in the blob below the left cam at 120 s", THESIS, "Sec. 3.5.2, Fig. 3.4",
                    "which shortens to form a kink or hook in the blob (seen most clearly in the lower region of the leftmost chamber at  $t = 120$  s)"),
    "ch3_resolution": Ref(None, "no change in the blob over the first revolution at 240 and 400 across; small differences grow after 120 s",
                          THESIS, "Sec. 3.5.3, Fig. 3.6",
                          "There is no change in the general shape of the coloured blob over the first cam revolution"),
    "ch3_ftle_ridges": Ref(None, "the ridges of forward and backward FTLE are the stable and unstable manifolds",
                           THESIS, "Sec. 3.6.1, Fig. 3.7",
                           "The maxima ridges in these plots clearly show the location of the main stable and unstable manifolds"),
    "ch3_homoclinic": Ref(None, "a hyperbolic point at the centre and many transverse homoclinic points around the cams",
                          THESIS, "Sec. 3.6.1, Fig. 3.8",
                          "the many homoclinic points formed as the two manifolds criss-cross each other around the cams"),
    "ch3_counter_interface": Ref(None, "counter-rotating: the left/right interface is preserved over about two revolutions, with a small flux near (60, 55) mm",
                                 THESIS, "Sec. 3.6.2, Fig. 3.9",
                                 "The interface between the two colours is preserved almost exactly"),
    "ch3_counter_manifold": Ref(60.0, "coincident vertical stable and unstable manifolds at x = 60 mm", THESIS,
                                "Sec. 3.6.2, Fig. 3.9",
                                "This shows a linear vertically orientated, strong unstable and stable manifold at  $x = 60$  mm"),
    "ch3_chambers_500": Ref(None, "by 500 s the outer regions are well mixed, the inner regions are not", THESIS,
                            "Sec. 3.6.3, Fig. 3.10",
                            "However, the inner regions are largely unmixed and are still primarily composed of their original particles"),
    "ch3_plateau": Ref(1000.0, "≈ 1000 s (8.3 revolutions)", THESIS, "Sec. 3.6.3, Fig. 3.12",
                       "all of the length scales plotted reach a plateau close to their maximums by around 1000 s (8.3 revolutions)"),
    "ch3_slope_chambers": Ref(None, "chambers: the slope of mean M increases with L (chaotic mixing)", THESIS,
                              "Sec. 3.6.3, Fig. 3.12", "it can be seen that the slope of  $M$  increases for larger length scales"),
    "ch3_slope_inner": Ref(None, "inner region: the slope increases for smaller L (diffusion), no plateau by 5000 s",
                           THESIS, "Sec. 3.6.3, Fig. 3.12", "The slope of  $M$  now increases for smaller length scales"),
    "ch3_inner_slow": Ref(5000.0, "not at its maximum by 5000 s", THESIS, "Sec. 3.6.3, Fig. 3.12",
                          "Even after 5000 s the average mixing measure still has not reached a maximum"),
    "ch3_lengths": Ref(15.0, "L = 0.8125 mm (W/150) to 15 mm (W/8)", THESIS, "Sec. 3.6.3",
                       "The largest radius used is  $L = 15$  mm, which is 1/8th of the domain width"),
    "ch3_length_min": Ref(0.8125, "0.8125 mm", THESIS, "Sec. 3.6.3",
                          "The smallest subregion radius used is  $L = 0.8125$  mm"),
    "ch3_map_length": Ref(3.25, "L = 3.25 mm", THESIS, "Sec. 3.6.3, Fig. 3.10",
                          "a length scale of  $L = 3.25$  mm"),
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
    "ch5_excess_dissipation": Ref(None, "excess numerical dissipation prevents the vortex from surviving once it has "
                                  "detached from the boundary", THESIS, "Sec. 1 (summary of Ch. 5), Sec. 5.3",
                                  "excess numerical dissipation prevents the vortex from surviving once it has detached from the boundary"),
    "ch5_converged": Ref(300, "no significant change in E(t) beyond 300 × 300 particles", THESIS, "Sec. 5.7, Fig. 5.7",
                         "once the number of particles has increased beyond 300x300 there is no longer a significant change in the results"),
    "ch7_wendland_dissipation": Ref(None, "the Wendland kernel's even particle distribution dramatically reduces the "
                                    "numerical dissipation", THESIS, "Sec. 1 (summary of Ch. 7)",
                                    "the Wendland kernel results in a very even distribution of particles, which dramatically reduces the numerical dissipation"),
    "ch4_k_accurate": Ref(0.26, "k ≈ 80 = 0.26 N (N = 300, forced run at t ≈ 31)", THESIS, "Sec. 4.5, Fig. 4.4",
                          "up to a wavenumber of  $k \\approx 80 = 0.26N$"),
    # ---------------------------------------------------------------- chapter 6: forced turbulence
    "ch6_n": Ref(300, "300²", THESIS, "Sec. 6.1.2", "Using a resolution of 300x300 particles"),
    "ch6_nu": Ref(5e-4, "5 × 10⁻⁴", THESIS, "Sec. 6.1.2",
                  "the input viscosity was set to  $\\nu = 5 \\times 10^{-4}$"),
    "ch6_A": Ref(6.0, "6", THESIS, "Sec. 6.1.1", "the input forcing amplitude is set to  $A = 6$"),
    "ch6_tau": Ref(0.01683, "0.01683", THESIS, "Sec. 6.1.1", "This corresponds to  $\\tau = 0.01683$"),
    "ch6_E_t60": Ref(700.0, "≈ 700", THESIS, "Sec. 6.3.1 (main run, Fig. 6.5)",
                     "$E(t) \\approx 700$  at  $t = 60$"),
    "ch6_E_steady": Ref(1300.0, "≈ 1300 ± 200 after t ≈ 180", THESIS, "Sec. 6.2.2, Fig. 6.5",
                        "fluctuates slowly around an average value of 1300"),
    "ch6_energy_loss": Ref(1e-3, "under 0.1 % of the forcing input", THESIS, "Fig. 6.5 caption",
                           "under 0.1% of the energy input from the forcing term"),
    "ch6_elastic": Ref(3.5, "≈ 3.5", THESIS, "Fig. 6.5 caption",
                       "The elastic energy is approximately constant at 3.5"),
    "molenaar_E": Ref(4500.0, "4500 (v_rms = 1.5)", MOLENAAR, "thesis Sec. 6.2.2",
                      "which corresponds to a kinetic energy of  $E = 4500$"),
    "ch6_L_late": Ref(-0.5, "−0.5 by t ≈ 100", THESIS, "Sec. 6.2.3, Fig. 6.6",
                      "before falling to -0.5 by  $t \\approx 100$"),
    "molenaar_L": Ref(0.6, "±0.6", MOLENAAR, "thesis Sec. 6.2.3", "remains near  $\\pm 0.6$"),
    "ch6_peak_t02": Ref(2, "k̃ = 2", THESIS, "Sec. 6.2.4, Fig. 6.7(a)",
                        "The peak at  $\\tilde{k} = 2$  quickly disappears"),
    "ch6_spectrum_slope": Ref(-3.4, "k^−3.4 for 1 < k̃ < 4.5", THESIS, "Sec. 6.2.4",
                              "approximately  $k^{-3.4}$  for  $1 < \\tilde{k} < 4.5$"),
    "ch6_spectrum_flat": Ref(-0.3, "k^−0.3 above k̃ = 4.5 (8.3 Δp)", THESIS, "Sec. 6.2.4",
                             "the spectrum starts to flatten to approximately  $k^{-0.3}$"),
    "ch6_Pv_slope": Ref(1.0, "k^1.0 above k̃ = 4.5", THESIS, "Sec. 6.2.4, Fig. 6.8",
                        "the spectrum approximately scales as  $k^{1.0}$"),
    "ch6_P_jump": Ref(1000, "changes of over 1000 between neighbours not uncommon", THESIS, "Sec. 6.2.5, Fig. 6.9",
                      "with pressure changes of over 1000 not uncommon between neighbouring particles"),
    "ch6_P_rise": Ref(3.5, "k̃ = 3.5 (10.7 Δp)", THESIS, "Sec. 6.2.5, Fig. 6.10",
                      "For  $\\tilde{k} > 3.5$  (wavelengths less than 10.7 particle spacings)"),
    "ch6_T_small": Ref(0.1, "0.1", THESIS, "Sec. 6.2.7, Fig. 6.12",
                       "scale as  $\\langle T \\rangle \\sim \\tilde{r}^{0.1}$"),
    "ch6_T_bend": Ref(20, "r̃ ≈ 20", THESIS, "Sec. 6.2.7, Fig. 6.12", "which occurs at  $\\tilde{r} \\approx 20$"),
    "ch6_T_pairs": Ref(100000, "100,000", THESIS, "Sec. 6.2.7, Fig. 6.12",
                       "was obtained by averaging 100,000 particle pairs"),
    "rivera_ecke_T": Ref(0.83, "0.83", RIVERA_ECKE, "thesis Sec. 6.2.7",
                         "$\\langle T \\rangle \\sim \\tilde{r}^{0.83}$"),
    "ch6_S2_small": Ref(1.7, "1.7", THESIS, "Sec. 6.2.6, Fig. 6.11", "where  $s \\approx 1.7$"),
    "ch6_S2_large": Ref(1.0, "1.0", THESIS, "Sec. 6.2.6, Fig. 6.11", "$s \\approx 1.0$"),
    "ch6_r_periodic": Ref(0.145, "0.145 (10 < t < 30)", THESIS, "Sec. 6.5",
                          "over the time period  $10 < t < 30$  gives a value of  $r = 0.145$"),
    "tran_bowman_r": Ref(0.3, "0.3 at Re = 2000", TRAN_BOWMAN, "thesis Sec. 6.5",
                         "for  $Re = 2000$  was  $r = 0.3$"),
    # Section 6.3 sweeps
    "ch6_cs_E60": Ref(1300.0, "≈ 1300 at t = 60 with c = 10 v_m and dt = h/(100 v_m)", THESIS, "Sec. 6.3.1, Fig. 6.13",
                      "whereas Figure 6.13(a) gives  $E(t) \\approx 1300$  at  $t = 60$"),
    "ch6_cs_none": Ref(40, "no cascade at c = 40 v_m", THESIS, "Sec. 6.3.1, Fig. 6.13",
                       "So much so that for  $c_s = 40v_m$  the cascade has disappeared entirely"),
    "ch6_res_dev_300": Ref(4.5, "k̃ ≈ 4.5 at 300²", THESIS, "Sec. 6.3.2, Fig. 6.16",
                           "deviates from  $k^{-3}$  at about  $\\tilde{k} = 4.5$"),
    "ch6_res_dev_1000": Ref(6.5, "k̃ ≈ 6.5 at 1000²", THESIS, "Sec. 6.3.2, Fig. 6.16",
                            "deviates at about  $\\tilde{k} = 6.5$"),
    "ch6_hdp4_gain": Ref(100, "almost 100 % more E at t = 60 with h/Δp = 4 than 1.95", THESIS, "Sec. 6.3.2, Fig. 6.17",
                         "By  $t = 60$  there is an almost 100% increase in  $E$"),
    "ch6_hdp13_E": Ref(175, "E never above 175 with h/Δp = 1.3 (not turbulent)", THESIS, "Sec. 6.3.2, Fig. 6.17",
                       "with  $E$  not rising above 175"),
    "ch6_visc_monaghan": Ref(750, "Monaghan ≈ Morris → E = 750", THESIS, "Sec. 6.3.3, Fig. 6.20",
                             "rising asymptotically to  $E = 750$"),
    "ch6_visc_cleary": Ref(500, "Cleary → E = 500", THESIS, "Sec. 6.3.3, Fig. 6.20",
                           "final total kinetic energy of  $E = 500$"),
    "ch6_smooth_sat": Ref(1000, "≈ 1000", THESIS, "Sec. 6.3.4, Figs. 6.21-6.23",
                          "The point at which the kinetic energy saturates is the same for all simulations "
                          "( $\\approx 1000$ )"),
    "ch6_smooth_loss": Ref(50, "about 50 % of the kinetic energy by t = 60 (300²)", THESIS, "Sec. 6.3.4, Fig. 6.24",
                           "approximately 50% of the total kinetic energy by  $t = 60$"),
    # Table 6.1 (mean +- std over 20 < t < 50; per unit mass). Its cubic rows only add up with nu = 3e-4.
    "t61_window": Ref((20.0, 50.0), "20 < t < 50", THESIS, "Sec. 6.4, Table 6.1",
                      "over the time period  $20 < t < 50$"),
    "t61_nu_ratio_cubic": Ref(3.4, "3.4 ± 0.105", THESIS, "Table 6.1", "$3.4 \\pm 0.105$"),
    "t61_nu_ratio_tuned": Ref(2.57, "2.57 ± 0.088", THESIS, "Table 6.1", "$2.57 \\pm 0.088$"),
    "t61_nu_ratio_walls": Ref(1.6, "1.6 ± 0.042", THESIS, "Table 6.1", "$1.6 \\pm 0.042$"),
    "t61_nu_ratio_periodic": Ref(1.5, "1.5 ± 0.194", THESIS, "Table 6.1", "$1.5 \\pm 0.194$"),
    "t61_fv_walls": Ref(0.0155, "0.0155 ± 0.1052", THESIS, "Table 6.1", "$0.0155 \\pm 0.1052$"),
    "t61_fv_periodic": Ref(0.03399, "0.034 ± 0.103", THESIS, "Table 6.1", "$0.03399 \\pm 0.1028$"),
    "t61_fFv_walls": Ref(0.1849, "0.185 ± 0.107", THESIS, "Table 6.1", "$0.1849 \\pm 0.1067$"),
    "t61_fFv_periodic": Ref(0.1918, "0.192 ± 0.102", THESIS, "Table 6.1", "$0.1918 \\pm 0.1015$"),
    "t61_w2_walls": Ref(211.9, "211.9 ± 14.5", THESIS, "Table 6.1", "$211.9 \\pm 14.49$"),
    "t61_w2_periodic": Ref(209.7, "209.7 ± 11.1", THESIS, "Table 6.1", "$209.7 \\pm 11.08$"),
    "t61_fpv_walls": Ref(-1.35e-4, "−1.35 × 10⁻⁴ ± 0.0033", THESIS, "Table 6.1",
                         "$-1.35 \\times 10^{-4} \\pm 0.0033$"),
    "t61_fpv_periodic": Ref(1.16e-4, "1.16 × 10⁻⁴ ± 0.020", THESIS, "Table 6.1",
                            "$1.16 \\times 10^{-4} \\pm 0.01997$"),
    "t61_fv_cubic": Ref(0.0074, "0.0074 ± 0.1088", THESIS, "Table 6.1", "$0.0074 \\pm 0.1088$"),
    "t61_fv_tuned": Ref(0.0172, "0.0172 ± 0.0988", THESIS, "Table 6.1", "$0.0172 \\pm 0.0988$"),
    "t61_fFv_cubic": Ref(0.1802, "0.180 ± 0.109", THESIS, "Table 6.1", "$0.1802 \\pm 0.1085$"),
    "t61_fFv_tuned": Ref(0.1717, "0.172 ± 0.099", THESIS, "Table 6.1", "$0.1717 \\pm 0.09899$"),
    "t61_w2_cubic": Ref(169.6, "169.6 ± 15.6", THESIS, "Table 6.1", "$169.6 \\pm 15.58$"),
    "t61_w2_tuned": Ref(200.34, "200.3 ± 12.9", THESIS, "Table 6.1", "$200.34 \\pm 12.89$"),
    "t61_fpv_cubic": Ref(-7.467e-5, "−7.5 × 10⁻⁵ ± 0.0035", THESIS, "Table 6.1",
                         "$-7.467 \\times 10^{-5} \\pm 0.00345$"),
    "t61_fpv_tuned": Ref(5.88e-6, "5.9 × 10⁻⁶ ± 0.0043", THESIS, "Table 6.1",
                         "$5.88 \\times 10^{-6} \\pm 0.0043$"),
    # Figs. 6.14, 6.18, 6.19: the sweeps' vorticity fields and viscous power
    "ch6_cs_vort": Ref(10, "the largest vortices at c = 10 v_m; at 40 v_m the vorticity looks like the forcing",
                       THESIS, "Sec. 6.3.1, Fig. 6.14",
                       "The vortex structures for  $c_s = 10v_m$  are much larger than the other simulations"),
    "ch6_hdp13_vort": Ref(1.3, "h/Δp = 1.3 is not turbulent, its flow correlated with the forcing", THESIS,
                          "Sec. 6.3.2, Fig. 6.18",
                          "the flow for  $h/\\Delta p = 1.3$  is clearly not turbulent and is instead highly "
                          "correlated with the forcing term"),
    "ch6_hdp4_pv": Ref(7, "the P_v slope of h/Δp = 4 turns negative above k̃ = 7", THESIS, "Sec. 6.3.2, Fig. 6.19",
                       "for  $\\tilde{k} > 7$  the gradient of the viscous power spectrum for  $h/\\Delta p = 4.0$  "
                       "becomes negative"),
    # Sec. 6.5, Fig. 6.28: the periodic box's kinetic energy
    "ch6_periodic_kink": Ref(100, "a kink at t ≈ 100", THESIS, "Sec. 6.5, Fig. 6.28",
                             "the strongest feature in the evolution of  $E$  is the kink that can be seen at  $t \\approx 100$"),
    "ch6_periodic_steady": Ref(200, "steady at t ≈ 200", THESIS, "Sec. 6.5, Fig. 6.28",
                               "the simulation reaches a steady state at  $t \\approx 200$"),
    # Sec. 6.3.5, Fig. 6.26: variable h
    "ch6_vh_rho": Ref((1000.34, 1000.23), "⟨ρ⟩ 1000.34 → 1000.23 over 0 < t < 60", THESIS, "Sec. 6.3.5, Fig. 6.26(b)",
                      "the average density reduces from  $\\langle \\rho \\rangle = 1000.34$  to  $\\langle \\rho \\rangle = 1000.23$"),
    # Sec. 6.6: the spinning (oscillating) box, after Wells et al. (2007)
    "ch6_spin_A": Ref(0.75, "0.75", THESIS, "Sec. 6.6", "The oscillation amplitude is  $A = 0.75$"),
    "ch6_spin_re": Ref(5000, "5000", THESIS, "Sec. 6.6", "a Reynolds number of  $Re = UL/\\nu = AL^2/\\nu = 5000$"),
    "ch6_spin_delta": Ref((0.05, 0.1), "δ = 0.05–0.1", THESIS, "Sec. 6.6",
                          "the thickness in the SPH simulation ranges from  $\\delta = 0.05$  to  $\\delta = 0.1$"),
    "ch6_spin_delta_pred": Ref(0.0561, "δ ≈ 0.0561 (6.6.2)", THESIS, "Sec. 6.6",
                               "this gives an estimated thickness of  $\\delta \\approx 0.0561$"),
    "ch6_spin_r": Ref((0.10, 0.15), "0.10 < r < 0.15", THESIS, "Sec. 6.6",
                      "have a radius that ranges within  $0.10 < r < 0.15$"),
    "ch6_spin_r_pred": Ref(0.134, "r = 0.134 (6.6.3)", THESIS, "Sec. 6.6",
                           "the expected radius of the input vortices is  $r = 0.134$"),
    "ch6_spin_wmax": Ref((18, 21), "18 < ω_max < 21", THESIS, "Sec. 6.6",
                         "the value recorded by the SPH simulation ranges between  $18 < \\omega_{max} < 21$"),
    "ch6_spin_wmax_pred": Ref(22.9, "ω_max ≈ 22.9 (6.6.4)", THESIS, "Sec. 6.6",
                              "This results in  $\\omega_{max} \\approx 22.9$  for this simulation"),
    "wells_wmax": Ref(25, "ω_max = 25", WELLS, "thesis Sec. 6.6",
                      "reports a maximum vorticity of  $\\omega_{max} = 25$"),
    "ch6_spin_wmean": Ref(5.6, "ω_mean = 5.6 over 9 < t̃ < 10", THESIS, "Sec. 6.6",
                          "was found to be  $\\omega_{mean} = 5.6$  over the time period  $9 < \\tilde{t} < 10$"),
    "wells_wmean": Ref(17.5, "ω_mean = 17.5", WELLS, "thesis Sec. 6.6",
                       "reports a value of  $\\omega_{mean} = 17.5$"),
    # ---------------------------------------------------------------- Sec. 2.12: parallel scaling
    "scaling_n": Ref(700, "700 × 700", THESIS, "Sec. 2.12, Fig. 2.5", "used  $700 \\times 700$  particles"),
    "scaling_cpus": Ref(36, "36", THESIS, "Sec. 2.12, Fig. 2.5",
                        "with a speed-up that is close to linear right up to 36 CPUs"),
    "scaling_per_cpu": Ref(13600, "13,600", THESIS, "Sec. 2.12",
                           "This corresponds to approximately 13,600 particles per CPU"),
    # ---------------------------------------------------------------- chapter 7: kernels and particle clumping
    "ch7_pairs": Ref(90000, "90,000", THESIS, "Fig. 7.2",
                     "Histogram of particle separations for 90000 random particle pairs"),
    "ch7_cubic_peak": Ref(1.0, "≈ 1", THESIS, "Sec. 7.1, Fig. 7.2", "A clear peak can be seen at  $q \\approx 1$"),
    "ch7_cubic_min": Ref(0.5, "≈ 0.5", THESIS, "Sec. 7.1, Fig. 7.2",
                         "There is also a minimum at  $q \\approx 0.5$"),
    "ch7_peak_follows_h": Ref(None, "the peak follows h when h varies at fixed Δp", THESIS, "Sec. 7.1",
                              "show that the peak in  $R_\\rho$  follows the value of  $h$"),
    "ch7_q0_peak": Ref(None, "the peak of R_ρ at q = q0", THESIS, "Sec. 7.2, Fig. 7.3",
                       "the peak in  $R_\\rho$  clearly corresponds with the location of the spline point"),
    "ch7_tuned_q0": Ref(0.5, "q0 = Δp/h = 0.5", THESIS, "Sec. 7.2, Fig. 7.4",
                        "a typical distribution of particles with  $q_0 = \\Delta p/h = 0.5$"),
    "ch7_anticlump": Ref(0.25, "lowers R_ρ over 0 < r < 0.25, not the peak", THESIS, "Sec. 7.2",
                         "While the addition of this term decreases  $R_\\rho$  over the range  $0 < r < 0.25$ , it "
                         "does not affect the location or size of the peak in  $R_\\rho$"),
    "ch7_wendland_peaks": Ref(None, "peaks at r = Δp and 2Δp (a regular distribution)", THESIS, "Sec. 7.3, Fig. 7.6",
                              "showing peaks corresponding to  $r = \\Delta p$  and  $r = 2\\Delta p$"),
    "ch7_cascade": Ref(None, "the cascade (growth of E) is greatest for the Wendland kernel", THESIS,
                       "Sec. 7.3, Fig. 7.7a", "is clearly greatest for the Wendland kernel"),
    "ch7_cubic_halts": Ref(None, "the cubic's dissipation halts the inverse cascade", THESIS, "Sec. 7.3, Fig. 7.7a",
                           "is enough to halt the inverse energy cascade entirely"),
    "ch7_dev_wendland": Ref(4.5, "> 4.5", THESIS, "Sec. 7.3, Fig. 7.7b",
                            "the Wendland kernel spectrum deviates from the expected  $k^{-3}$  scaling for  "
                            "$\\tilde{k} > 4.5$"),
    "ch7_dev_cubic": Ref(3, "> 3", THESIS, "Sec. 7.3, Fig. 7.7b",
                         "both the Cubic Spline spectra deviate for  $\\tilde{k} > 3$"),
    "ch7_qm_cubic": Ref(0.67, "0.67", THESIS, "Sec. 7.4", "( $q_m = 0.67$ )"),
    "ch7_qm_wendland": Ref(0.5, "0.5", THESIS, "Sec. 7.4", "( $q_m = 0.5$ )"),
    "ch7_hdp13": Ref(1.0, "still clumps, maximum of R_ρ at q = 1", THESIS, "Sec. 7.4, Fig. 7.9c",
                     "yet there is still significant particle clumping as indicated by the maxima in  $R_\\rho$  at  "
                     "$q = 1$"),
    "ch7_hdp4": Ref(None, "no significant clumping", THESIS, "Sec. 7.4, Fig. 7.9d",
                    "yet there is no significant particle clumping"),
    "ch7_tensile": Ref(None, "equal q_m h/Δp gives the same tensile-instability criterion, yet the clumping differs",
                       THESIS, "Sec. 7.4", "therefore the Tensile Instability cannot be the source of this clumping"),
    "ch7_ft_zeros_cubic": Ref(None, "k̄ = n", THESIS, "Sec. 7.5, Fig. 7.10",
                              "the Cubic Spline spectra has zeros occurring at  $\\bar{k} = n$"),
    "ch7_ft_zeros_tuned": Ref(None, "k̄ = 2n", THESIS, "Sec. 7.5, Fig. 7.10",
                              "the Tuned Cubic Spline has zeros at  $\\bar{k} = 2n$"),
    "ch7_ft_positive": Ref(None, "Gaussian and Wendland strictly positive", THESIS, "Sec. 7.5, Fig. 7.10",
                           "Both the Gaussian and the Wendland kernels have no zeros and are strictly positive"),
    "ch7_sign_band": Ref(None, "the first negative band of Ŵ_g at λ̄ ≈ q0", THESIS, "Sec. 7.5, Fig. 7.11b",
                         "the first negative region of  $\\widehat{W}_g$  occurs near this line for all values of  "
                         "$q_0$"),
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
