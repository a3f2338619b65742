// Compiled by the test packaging.alignment_mismatch_refused for AVX2 without the alignment the
// simcar::simcar target passes on: simcar/model/state.hpp must stop it with its #error (a
// program built so would lay the library's structs out differently from the library).
#include "simcar/model/state.hpp"

int main() { return simcar::model::kStates == 32 ? 0 : 1; }
