# Clamp (thrust) force from the through-hole load cell (HX711), one message per load-cell sample.
std_msgs/Header header          # stamp: time of the load-cell sample
float64 force                   # N, compressive (nose pressed onto the panel) positive
float64 threshold               # N, clamp force required before drilling (bridge interlock)
bool above_threshold            # force >= threshold and the sample is fresh
float64 sample_rate             # Hz, configured HX711 rate (10 or 80)
bool stale                      # true when no new sample arrived within the staleness timeout
