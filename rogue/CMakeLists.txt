# rogue: resbed-rogue, the outsider of the attack kind rogue_participant
# (attacker/rogue_participant.hpp): a thin shell the launcher starts on the
# run's domain, outside the lockstep.
resbed_process(LIBRARY resbed_rogue_lib EXECUTABLE resbed-rogue PRIVATE_LIBS resbed_attacker_lib)
