*KEYWORD
$ Miniature copper Taylor bar for weft-gap: taylor_gap.k at 1/10 geometric scale (L0 = 2.347 mm,
$ D0 = 0.762 mm, the mesh mesh_coarse_s10.k / mesh_medium_s10.k: every coordinate of
$ mesh_coarse.k / mesh_medium.k x 0.1, the same topology), the same material, speeds and
$ switches; the times (end, d3plot and glstat intervals) x 0.1. Why: at the same impact speed the
$ stresses and L_f / L0 of a rate-independent bar are those of the full bar (the equations have
$ no length scale: the time scales with the length), while the strain rate is 10 times higher,
$ so a Cowper-Symonds term (rate / SRC)^(1/SRP) moves by 10^(1/SRP) between the two bars at the
$ same deformation; a re-tuned SIGY cannot mimic that. The numerical terms are scale-free as
$ well: the stable step ~ element size / wave speed, the bulk viscosity q = rho l (Q1^2 l e^2 -
$ Q2 c e) (l e invariant), the stiffness hourglass QM x modulus x (gradient^2 / volume) per unit
$ hourglass displacement (force ~ stress x length^2, as the element's own stress force).
$ tests/gap/test_gap_scaled.cpp checks L_f / L0 of the two bars against each other.
*PARAMETER
$#   prmr1      val1     prmr2      val2     prmr3      val3     prmr4      val4
R V0          210.0 R SIGY        4.0e8 R SCALE         1.0 R ETAN        1.0e8
R BETA          1.0 R SRC           0.0 R SRP           5.0 R FRIC          0.0
R QM           0.05 I IHQ             4 R TSSFAC        0.9 R RO         8900.0
*PARAMETER_EXPRESSION
$ static strength scale: SIGY x SCALE (a re-tuning of SIGY by construction)
R SIGYE     sigy*scale
*TITLE
weft-gap Taylor bar 1/10: copper L 2.347 mm D 0.762 mm on a rigid wall (quarter, SI)
*CONTROL_TERMINATION
$#  endtim
   8.0e-06
*CONTROL_TIMESTEP
$#  dtinit    tssfac
       0.0   &TSSFAC
*DATABASE_BINARY_D3PLOT
$#      dt
   5.0e-07
*DATABASE_GLSTAT
$#      dt    binary
   1.0e-08         1
*PART
$#                                                                         title
copper rod
$#     pid     secid       mid     eosid      hgid      grav    adpopt      tmid
         1         1         1         0         1         0         0         0
*SECTION_SOLID
$#   secid    elform       aet
         1         1         0
*MAT_PLASTIC_KINEMATIC
$#     mid        ro         e        pr      sigy      etan      beta
         1       &RO   1.17e11      0.35    &SIGYE     &ETAN     &BETA
$#     src       srp        fs        vp
      &SRC      &SRP    1.0e20       0.0
*HOURGLASS
$#    hgid       ihq        qm
         1      &IHQ       &QM
*INITIAL_VELOCITY_GENERATION
$#      id      styp     omega        vx        vy        vz     ivatn      icid
         1         2       0.0       0.0       0.0      -&V0         0         0
$#      xc        yc        zc        nx        ny        nz     phase    irigid
       0.0       0.0       0.0       0.0       0.0       0.0         0         0
*RIGIDWALL_PLANAR
$#    nsid    nsidex     boxid    offset     birth     death     rwksf
         0         0         0       0.0       0.0    1.0e20       1.0
$#      xt        yt        zt        xh        yh        zh      fric      wvel
       0.0       0.0       0.0       0.0       0.0       1.0     &FRIC       0.0
*INCLUDE
mesh_coarse_s10.k
*END
