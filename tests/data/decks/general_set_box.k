*KEYWORD
$ Written for weft's corpus: *DEFINE_BOX and *SET_NODE_GENERAL (BOX option) choosing the clamped nodes.
*TITLE
shell strip clamped through a box-selected general node set
*CONTROL_TERMINATION
$#   endtim    endcyc     dtmin    endeng    endmas
       1.0
*CONTROL_TIMESTEP
$#   dtinit    tssfac      isdo    tslimt     dt2ms      lctm     erode     ms1st
       0.0       0.9
*DATABASE_GLSTAT
$#       dt    binary      lcur     ioopt
       0.1         1
*DATABASE_MATSUM
$#       dt    binary      lcur     ioopt
       0.1         1
*DATABASE_BINARY_D3PLOT
$#       dt      lcdt      beam     npltc    psetid
       0.1
*PART
plate
$#     pid     secid       mid     eosid      hgid      grav    adpopt      tmid
         1         1         1         0         0         0         0         0
*SECTION_SHELL
$#    secid    elform      shrf       nip     propt   qr/irid     icomp     setyp
         1         2       1.0         5       1.0         0         0         1
       1.0       1.0       1.0       1.0
*MAT_ELASTIC
$#      mid        ro         e        pr
         1 7.850e-06     210.0       0.3
*SET_NODE_LIST
$#     sid       da1       da2       da3       da4    solver
         1       0.0       0.0       0.0       0.0      MECH
         1         6
*BOUNDARY_SPC_SET
$#     nsid       cid      dofx      dofy      dofz     dofrx     dofry     dofrz
         1         0         1         1         1         1         1         1
*DEFINE_CURVE
$#     lcid      sidr       sfa       sfo      offa      offo
         1
                 0.0                 0.0
                 1.0                 1.0
*DEFINE_BOX
$#    boxid       xmn       xmx       ymn       ymx       zmn       zmx
         1      -1.0       1.0      -1.0      11.0      -1.0       1.0
*SET_NODE_GENERAL
         2       0.0       0.0       0.0       0.0      MECH
       BOX         1
*BOUNDARY_SPC_SET
$#     nsid       cid      dofx      dofy      dofz     dofrx     dofry     dofrz
         2         0         1         1         1         1         1         1
*NODE
$#   nid               x               y               z      tc      rc
       1               0               0               0       0       0
       2              25               0               0       0       0
       3              50               0               0       0       0
       4              75               0               0       0       0
       5             100               0               0       0       0
       6               0              10               0       0       0
       7              25              10               0       0       0
       8              50              10               0       0       0
       9              75              10               0       0       0
      10             100              10               0       0       0
*ELEMENT_SHELL
$#   eid     pid      n1      n2      n3      n4
       1       1       1       2       7       6
       2       1       2       3       8       7
       3       1       3       4       9       8
       4       1       4       5      10       9
*END
