string PROGRAM_STATE_DRAFT = "DRAFT"
string PROGRAM_STATE_FINAL = "FINAL"

string name
string description
uint64 created_date
uint64 last_saved_date
uint64 last_modified_date
string program_state
