#include "chapters/all.hpp"

#include <mutex>
#include <set>

#include "agents/reference_kinds.hpp"
#include "attacker/attack_kinds.hpp"
#include "chapters/ch1/register.hpp"
#include "chapters/ch3/register.hpp"
#include "chapters/ch4/register.hpp"
#include "chapters/ch5/register.hpp"
#include "chapters/ch6/register.hpp"
#include "plant/reference_kinds.hpp"
#include "python/register.hpp"
#include "resbed/registry.hpp"

namespace resbed::chapters {

void register_all(Registry& registry) {
  static std::mutex mutex;
  static std::set<const Registry*> done;
  std::lock_guard lock(mutex);
  if (!done.insert(&registry).second) return;
  register_linear_exosystem(registry);
  register_luenberger(registry);
  register_local_luenberger(registry);
  register_attack_kinds(registry);
  register_python_kinds(registry);
  ch1::register_kinds(registry);
  ch3::register_kinds(registry);
  ch4::register_kinds(registry);
  ch5::register_kinds(registry);
  ch6::register_kinds(registry);
  register_fmu(registry);  // last: the kinds' listings keep their order
}

void register_all() { register_all(resbed::registry()); }

}  // namespace resbed::chapters
