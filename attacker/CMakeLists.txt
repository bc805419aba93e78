# attacker: the attack transforms (pure), the middlebox node shell, and
# resbed-attacker. muparser evaluates the FDI/sparse signal expressions.
resbed_process(LIBRARY resbed_attacker_lib EXECUTABLE resbed-attacker PRIVATE_LIBS muparser::muparser)
