uint32 major
uint32 minor
uint32 bugfix
uint32 build
