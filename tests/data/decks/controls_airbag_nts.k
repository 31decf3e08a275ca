*KEYWORD
$ Written for weft's corpus; the keyword set of pydyna tests/testfiles/pre_reference/test_mech.k
$ (CONTROL_ACCURACY, CONTROL_BULK_VISCOSITY, CONTROL_ENERGY, CONTROL_HOURGLASS, DATABASE_ABSTAT/
$ RBDOUT/RWFORC/EXTENT_BINARY, CONTACT_NODES_TO_SURFACE, RIGIDWALL_PLANAR_ID,
$ AIRBAG_SIMPLE_AIRBAG_MODEL) on a small shell model of its own. Units mm, ms, kg, kN, GPa.
*TITLE
control cards, airbag and nodes-to-surface contact
*CONTROL_ACCURACY
$#      osu       inn    pidosu      iacc     exacc
         1         4         0         1       0.0
*CONTROL_BULK_VISCOSITY
$#       q1        q2      type     btype    tstype
       1.5      0.06        -2         0         0
*CONTROL_ENERGY
$#     hgen      rwen    slnten     rylen     irgen     maten     drlen     disen
         2         2         2         1         2         1         1         1
*CONTROL_HOURGLASS
$#      ihq        qh
         2       0.0
*CONTROL_TERMINATION
$#   endtim    endcyc     dtmin    endeng    endmas
      30.0
*CONTROL_TIMESTEP
$#   dtinit    tssfac      isdo    tslimt     dt2ms      lctm     erode     ms1st
       0.0       0.9
*DATABASE_GLSTAT
$#       dt    binary      lcur     ioopt
       0.2         1
*DATABASE_MATSUM
$#       dt    binary      lcur     ioopt
       0.2         1
*DATABASE_BINARY_D3PLOT
$#       dt      lcdt      beam     npltc    psetid
       3.0
*DATABASE_ABSTAT
$#       dt    binary      lcur     ioopt
       0.2         1         0         1
*DATABASE_RBDOUT
$#       dt    binary      lcur     ioopt
       0.2         1         0         1
*DATABASE_RWFORC
$#       dt    binary      lcur     ioopt
       0.2         1         0         1
*DATABASE_RCFORC
$#       dt    binary      lcur     ioopt
       0.2         1         0         1
*PART
bag
$#     pid     secid       mid     eosid      hgid      grav    adpopt      tmid
         1         1         1         0         0         0         0         0
*PART
plate
$#     pid     secid       mid     eosid      hgid      grav    adpopt      tmid
         2         1         1         0         0         0         0         0
*SECTION_SHELL
$#    secid    elform      shrf       nip     propt   qr/irid     icomp     setyp
         1         2       1.0         2       1.0         0         0         1
       0.5       0.5       0.5       0.5
*MAT_ELASTIC
$#      mid        ro         e        pr
         1 1.000e-06       0.5       0.3
*SET_PART_LIST
         1       0.0       0.0       0.0       0.0      MECH
         1
*CONTACT_NODES_TO_SURFACE
$#    surfa     surfb  surfatyp  surfbtyp   saboxid   sbboxid      sapr      sbpr
         1         2         2         3         0         0         0         0
       0.5       0.5       0.0       0.0       0.0         0       0.0       0.0
       1.0   0.06667       0.0       0.0       1.0       1.0       1.0       1.0
*RIGIDWALL_PLANAR_ID
$#       id                                                                 title
         1
         0         0         0       0.0       0.0       0.0       0.0
       0.0       0.0      -1.0       0.0       0.0       1.0       0.5       0.0
*DEFINE_CURVE
$#     lcid      sidr       sfa       sfo      offa      offo    dattyp     lcint
         1         0       1.0       1.0       0.0       0.0         0         0
                 0.0                 0.0
               0.032                26.0
                0.08                 0.1
*AIRBAG_SIMPLE_AIRBAG_MODEL
$#      sid    sidtyp      rbid      vsca      psca      vini       mwd      spsf
         1         1         0       0.0       0.0       0.0       0.0       0.0
    1736.0    2430.0    1200.0         1       0.7       0.0      14.7 3.821e-06
         0
*NODE
$#   nid               x               y               z      tc      rc
       1               0               0               0       0       0
       2               8               0               0       0       0
       3              16               0               0       0       0
       4               0               8               0       0       0
       5               8               8               0       0       0
       6              16               8               0       0       0
       7               0              16               0       0       0
       8               8              16               0       0       0
       9              16              16               0       0       0
      10               0               0               5       0       0
      11               8               0               5       0       0
      12              16               0               5       0       0
      13               0               8               5       0       0
      14               8               8               5       0       0
      15              16               8               5       0       0
      16               0              16               5       0       0
      17               8              16               5       0       0
      18              16              16               5       0       0
*ELEMENT_SHELL
$#   eid     pid      n1      n2      n3      n4
       1       1       1       2       5       4
       2       1       2       3       6       5
       3       1       4       5       8       7
       4       1       5       6       9       8
      11       2      10      11      14      13
      12       2      11      12      15      14
      13       2      13      14      17      16
      14       2      14      15      18      17
*END
