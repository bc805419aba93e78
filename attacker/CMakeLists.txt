# attacker: the attack transforms (pure), the middlebox node shell, and
# resbed-attacker.
resbed_process(LIBRARY resbed_attacker_lib EXECUTABLE resbed-attacker)
