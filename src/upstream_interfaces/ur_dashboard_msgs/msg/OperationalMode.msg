string MANUAL = MANUAL
string AUTOMATIC = AUTOMATIC

string mode
