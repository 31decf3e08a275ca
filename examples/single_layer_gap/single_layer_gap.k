*KEYWORD
$ weft-gap template of the fabric campaign (campaign.toml): examples/single_layer/single_layer.k
$ with the effect catalogue's switches as *PARAMETER names, the layer and the bullet mesh included
$ before it as examples/single_layer/run.sh --small includes them. Every value below is the
$ master deck's / the recipe's (the effects' "off"); weft-gap rewrites the *PARAMETER card of a
$ name it sets. The layer include is made by prepare.sh (out/ of the repository, git-ignored).
$   fsk     bullet-yarn static friction FS (the study's FSk; a case parameter)
$   fdr     bullet-yarn dynamic / static friction FD / FS (1: Coulomb, the master's FS = FD)
$   dck     bullet-yarn decay coefficient DC [s/m]: mu = FD + (FS - FD) exp(-DC |v_rel|)
$   endtim  end time [s];  vz  bullet velocity [m/s] (campaign: -400, README says why)
$   ysigy   yarn MAT_003 SIGY [Pa] (yield = the strength the yarn carries to erosion at FS 0.04)
$   ysrc, ysrp  yarn Cowper-Symonds SRC [1/s], SRP (0: no rate effect)
$   fss     yarn-yarn friction FS = FD of the layer's single surface contact (recipe 0.2)
$   yysfs   SFSA = SFSB of that contact (penalty scale, recipe 0.1)
$   memr    membrane (far field) E ratio to the yarn's 90 GPa (recipe 0.3; G = 0.0042 E kept)
$   bsrc    lead bullet Cowper-Symonds SRC [1/s] (Table 2: 600, SRP 3)
$   sofscl  bullet-yarn SOFT 1 stiffness scale;  tssfac  TSSFAC
*PARAMETER
$#   prmr1      val1
R fsk            0.1
R fdr            1.0
R dck            0.0
R endtim     7.0e-05
R vz          -400.0
R dt2ms      -7.0e-9
R ysigy       3.6e+9
R ysrc           0.0
R ysrp           0.0
R fss            0.2
R yysfs          0.1
R memr           0.3
R bsrc         600.0
R sofscl         0.1
R tssfac         0.9
*PARAMETER_EXPRESSION
$#    name expression
R fdk     fdr*fsk
R mem_e   memr*9.0e10
R mem_g   0.0042*mem_e
*INCLUDE
../../out/single_layer_gap/layer_param.k
*INCLUDE
../single_layer/small/bullet_mesh_small.k
*TITLE
weft-gap fabric campaign: lead bullet into the small single-layer stand-in (quarter, SI)
$
$ ---------------------------------------------------------------------- control
$ Selective mass scaling (the study's section 3: mass is added to shells whose step falls
$ under a limit): DT2MS = &dt2ms < 0 adds mass to the elements whose step would fall below
$ TSSFAC x |DT2MS| (6.3e-9 s; the undeformed yarn shells step at 1.35e-8 s, shells crushed
$ under the bullet nose fall to 2e-9 s without it). The mass added is glstat added_mass.
$ No step-collapse erosion (ERODE 0): yarns fail only by their law (the recipe's: MAT_003, FS 0.04).
*CONTROL_TERMINATION
$#  endtim    endcyc     dtmin    endeng    endmas
   &endtim         0
*CONTROL_TIMESTEP
$#  dtinit    tssfac      isdo    tslimt     dt2ms      lctm     erode     ms1st
       0.0   &tssfac         0       0.0    &dt2ms         0         0
$ The layer's yarn-yarn single surface contact under LS-DYNA's default SSTHK 0, as the layer is
$ woven (its recipe's [contact] ssthk = 0): a strip's contact thickness is at most 0.4 x its
$ shortest edge, 0.4 x 0.125 = 0.05 mm for the 0.156 / 0.071 mm strips. The exported layer
$ states the same *CONTROL_CONTACT; weft refuses the deck if the two differ. Card 1 at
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
     &bsrc       3.0       0.0       0.0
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
      &fsk      &fdk      &dck       0.0       0.0         0       0.0     1e+20
$#    sfsa      sfsb      sast      sbst     sfsat     sfsbt       fsf       vsf
       1.0       1.0
$#    isym    erosop      iadj
         0         1         1
$#    soft    sofscl    lcidab    maxpar     sbopt     depth     bsort    frcfrq
         1   &sofscl
$
*END
