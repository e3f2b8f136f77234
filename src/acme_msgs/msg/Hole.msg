# One hole to drill: an identifier and the TCP pose in the ACME base frame {0}.
string id                       # hole id from the poses file (line-based when the file gives none)
geometry_msgs/Pose pose         # m; orientation from the two tilts (A roll, B pitch); z = nose on the panel
string source                   # where the hole comes from, e.g. "panel.txt:12" (file:line), for messages
geometry_msgs/Vector3 normal    # unit surface normal in {0} (CAD hole lists); all zero when the program gives none
