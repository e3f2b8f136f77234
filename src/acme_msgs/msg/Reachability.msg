# Whether one TCP pose can be reached, and if not which limit or defect prevents it.
bool reachable
string violated                 # empty when reachable; else the limit or defect, e.g. "d1 (Z)", "not a rigid transform"
float64 excess                  # amount beyond the limit in that limit's unit (m or rad); 0 when reachable
string message                  # human-readable explanation
