// resbed-rogue: the outsider of a rogue_participant attack (rogue_outsider.hpp).
#include "chapters/all.hpp"
#include "rogue/rogue_outsider.hpp"

int main(int argc, char** argv) {
  resbed::chapters::register_all();
  return resbed::rogue_main(argc, argv);
}
