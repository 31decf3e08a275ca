$ Candidate (h4): ../single_layer.k with stiffness hourglass control for the parts without a
$ *HOURGLASS (the yarns, the membrane): *CONTROL_HOURGLASS IHQ 4, QH 0.05 (in place of the
$ viscous IHQ 1, QM 0.1, LS-DYNA's default, which the study presumably kept).
*KEYWORD
$ The study's single layer perforated by the lead bullet (section 4.3, Fig. 14; PHYSICS.md
$ sections 1-2): the 6 mm lead bullet (weft-mesh bullet, 2.6 g) at 300 m/s into one Twaron
$ CT709 layer, patch 20 x 20 yarns + orthotropic membrane to 1 m x 1 m with free edges,
$ quarter model (symmetry planes x = 0 and y = 0). Yarn-yarn friction FSs = 0.2 (in the woven
$ layer's own single-surface contact); bullet-yarn friction FSk = &fsk. Units kg, m, s.
$
$ The layer is an include made by the weaver: examples/single_layer/run.sh weaves it and writes
$ the deck that defines the parameters and includes the layer, the bullet mesh and this file
$ (the same master serves the study's layer and the small stand-in of small/). Parameters
$ defined before this file win (weft keeps the first definition of a parameter):
$   fsk     bullet-yarn friction (study: 0, 0.1, 0.2)
$   endtim  end time [s]
$   vz      bullet velocity along z [m/s] (towards the fabric: negative)
$   dt2ms   DT2MS of *CONTROL_TIMESTEP (selective mass scaling; 0: none)
*PARAMETER
$#   prmr1      val1
R fsk            0.1
R endtim     6.0e-05
R vz          -300.0
R dt2ms      -7.0e-9
*TITLE
Lead bullet 2.6 g at 300 m/s into one Twaron CT709 layer (quarter, SI)
$
$ ---------------------------------------------------------------------- control
$ Selective mass scaling (the study's section 3: mass is added to shells whose step falls
$ under a limit): DT2MS = &dt2ms < 0 adds mass to the elements whose step would fall below
$ TSSFAC x |DT2MS| (6.3e-9 s; the undeformed yarn shells step at 1.35e-8 s, shells crushed
$ under the bullet nose fall to 2e-9 s without it). The mass added is glstat added_mass.
$ No step-collapse erosion (ERODE 0): yarns fail only by their law (the recipe's: MAT_003, FS 0.04).
*CONTROL_HOURGLASS
$#     ihq        qh
         4      0.05
*CONTROL_TERMINATION
$#  endtim    endcyc     dtmin    endeng    endmas
   &endtim         0
*CONTROL_TIMESTEP
$#  dtinit    tssfac      isdo    tslimt     dt2ms      lctm     erode     ms1st
       0.0       0.9         0       0.0    &dt2ms         0         0
$ The layer's yarn-yarn single surface contact under LS-DYNA's default SSTHK 0, as the layer is
$ woven (the recipes' [contact] ssthk, default 0; ../single_layer.k states the same card): a
$ strip's contact thickness is at most 0.4 x its shortest edge. Stated here so that the deck
$ says what it runs; weft refuses it if the layer's own *CONTROL_CONTACT differs. Card 1 at
$ LS-DYNA's defaults.
*CONTROL_CONTACT
$#  slsfac    rwpnal    islchk    shlthk    penopt    thkchg     orien    enmass
       0.1       0.0         1         0         1         0         1         0
$#  usrstr    usrfrc     nsbcs    interm     xpene     ssthk      ecdt   tiedprj
         0         0         0         0       0.0         0         0         0
$
$ ---------------------------------------------------------------------- output
$ States every 1 us: the fabric deflection zi/zp is read from them (tools/post/single_layer.cpp).
*DATABASE_BINARY_D3PLOT
$#      dt
   1.0e-06
*DATABASE_GLSTAT
   1.0e-07         1
*DATABASE_MATSUM
   1.0e-07         1
*DATABASE_RCFORC
   1.0e-07         1
$
$ ---------------------------------------------------------------------- symmetry (layer)
$ Node sets 1 (x = 0) and 2 (y = 0) of the woven layer; the bullet mesh brings its own SPCs.
*BOUNDARY_SPC_SET
$#    nsid       cid      dofx      dofy      dofz     dofrx     dofry     dofrz
         1         0         1         0         0
*BOUNDARY_SPC_SET
         2         0         0         1         0
$
$ ---------------------------------------------------------------------- bullet
*PART
$#                                                                         title
lead bullet
$#     pid     secid       mid     eosid      hgid
        10        10        10         0        10
*SECTION_SOLID
$#   secid    elform
        10         1
$ Table 2: RO 11270, E 17 GPa, PR 0.4, SIGY 8 MPa, ETAN 15 MPa, BETA 0.2 (section 4.2's best
$ fit), Cowper-Symonds SRC 600 SRP 3, no erosion (FS 0): the study reports the bullet's
$ plastic strain, not lost lead.
*MAT_PLASTIC_KINEMATIC
$#     mid        ro         e        pr      sigy      etan      beta
        10   11270.0    1.7e10       0.4     8.0e6    1.5e07       0.2
$#     src       srp        fs        vp
     600.0       3.0       0.0       0.0
*HOURGLASS
$#    hgid       ihq        qm
        10         4      0.05
*INITIAL_VELOCITY_GENERATION
$#      id      styp     omega        vx        vy        vz     ivatn      icid
        10         2       0.0       0.0       0.0       &vz         0         0
$#      xc        yc        zc        nx        ny        nz     phase    irigid
       0.0       0.0       0.0       0.0       0.0       0.0         0         0
$
$ ---------------------------------------------------------------------- bullet-yarn contact
$ Bullet (part 10, side A) against the yarns (part set 1 of the layer: yarn and yarn_nofail,
$ side B), Coulomb friction FS = FD = FSk (the study uses static friction only), SOFT 1
$ (SOFSCL 0.1, stiffness from nodal mass / dt^2, as the lead-plate example). Eroding: the
$ yarn surface follows the broken elements. Contact id 10 (rcforc.csv; weft-post reads it).
*CONTACT_ERODING_SURFACE_TO_SURFACE_ID
$#     cid                                                                 heading
        10bullet-yarns
$#   surfa     surfb  surfatyp  surfbtyp   saboxid   sbboxid      sapr      sbpr
        10         1         3         2
$#      fs        fd        dc        vc       vdc    penchk        bt        dt
      &fsk      &fsk       0.0       0.0       0.0         0       0.0     1e+20
$#    sfsa      sfsb      sast      sbst     sfsat     sfsbt       fsf       vsf
       1.0       1.0
$#    isym    erosop      iadj
         0         1         1
$#    soft    sofscl    lcidab    maxpar     sbopt     depth     bsort    frcfrq
         1       0.1
$
$ The bullet mesh (bullet_mesh.k, or small/bullet_mesh_small.k for the test-suite stand-in) is
$ included by the deck run.sh writes, with the layer.
*END
