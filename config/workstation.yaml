# Workstation profile: the default profile (config.yaml) plus what it cannot afford, overnight on 2 cores (about
# 6 h with `snakemake --cores 2`; <= 10 h): chapter 6's main run as a resolution ladder to t = 60 (48^2 ... 192^2,
# and the literal reading of the forcing (6.1.10) at 96^2 and 192^2 beside our width reading), Table 6.1's kernel rows
# and chapter 7's q0 sweep at 128^2 (the forcing at 16 dp instead of 8), the oscillating box at 200^2 and the
# same-field study with the thesis' method at n = 300 (the thesis' resolution). Everything else is the default's.
#   snakemake --cores 2 --configfile config/workstation.yaml      (-n: what it would run)
# Mappings below are laid over config.yaml key by key (Snakefile: `extends`); lists and numbers replace.
extends: config.yaml
profile: workstation

forced:
  runs:
    # the ladder of the main run (role sweep, in the resolution figure; the main run is 96^2), all to t = 60
    res48: {t_end: 60, sweeps: [resolution]}   # not the sound-speed sweep's pair here (base64 and res64 are, at 64^2)
    res64: {role: sweep, n: 64, t_end: 60, sweeps: [resolution, sound_speed], label: "64²"}
    res128: {role: sweep, n: 128, t_end: 60, sweeps: [resolution, kernel],   # and the kernel sweep's Wendland row
             label: "128²"}
    res192: {role: sweep, n: 192, t_end: 60, sweeps: [resolution], label: "192²"}
    # the literal reading of (6.1.10) (a quarter of the power), beside the main run and the 192^2 rung (width)
    main_literal: {role: sweep, n: 96, t_end: 60, label: "96², literal forcing",
                   overrides: {forcing_length: half_width}}
    res192_literal: {role: sweep, n: 192, t_end: 60, label: "192², literal forcing",
                     overrides: {forcing_length: half_width}}
    # Table 6.1's kernel rows at 128^2 to t = 50 (the window 20-50): base64 keeps the other 64^2 sweeps
    base64: {sweeps: [h_over_dp, viscosity, smoothing, smoothing_length, sound_speed]}
    # the sphmix method beside the main run, and the periodic box at its resolution (the default: 64^2 and 80^2)
    main_sphmix: {n: 96, t_end: 60}
    periodic: {n: 96}
    # the sound-speed sweep at 64^2 to t = 15, base64 its time-step pair to t = 30 and res64 c10's to t = 60 (the
    # default profile: 48^2 to t = 10)
    c10: {n: 64, t_end: 60}   # the time-step pair of res64 at t = 60 (the thesis: E(60) 700 -> 1300)
    c20: {n: 64, t_end: 15}
    c40: {n: 64, t_end: 15}
    cubic: {n: 128, t_end: 50}
    tuned: {n: 128, t_end: 50}
    cubic_nu3: {n: 128, t_end: 50}
  spinning:
    runs:
      spin: {n: 200}
      spin_sphmix: {n: 200}

kernels:
  runs:
    # chapter 7's q0 sweep at 128^2 (with tuned, q0 = 0.5, above): does R_rho's peak move to q0 as the forcing
    # wavelength goes from 8 dp to 16 dp (the regime), or stay at the 2D transform's q* (the kernel)?
    cubic_noac: {n: 128}
    q075: {n: 128}   # to t = 15 as in the default profile (R_rho from t = 10)
    q150: {n: 128}
    # the higher-order kernels to t = 30, so that they have nu_eff (the default profile: R_rho only, to t = 15),
    # and the quintic spline, which reaches 3h (2.4x a step); at h/dp 1.3 its 3h reaches as far as the Wendland's
    # 2h at 1.95: the same neighbours (1.2x the step measured, 1.8x per unit time: h/dp 1.3 also shortens the dt)
    wendland_c4: {t_end: 30}
    wendland_c6: {t_end: 30}
    quintic: {n: 64, t_end: 30, overrides: {kernel: quintic_spline}}
    quintic_h13: {n: 64, t_end: 30, overrides: {kernel: quintic_spline, h_over_dp: 1.3}}
  use:
    fig_7_7: [cubic_noac, tuned, res128]
    beyond: [base64, wendland_c4, wendland_c6, quintic, quintic_h13]

decaying:
  n: 48   # the ensemble at 48^2 (the default profile: 40^2)

same_field:
  runs:
    sphmix_n120: {t_end: 4}
    thesis_n300: {field: thesis, n: 300, t_end: 1, option: thesis}    # the thesis' method at its resolution
    sphmix_n300: {field: thesis, n: 300, t_end: 1, option: sphmix}
