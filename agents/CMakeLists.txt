# agents: the estimators (pure), the agent node shell, and resbed-agent.
resbed_process(LIBRARY resbed_agents_lib EXECUTABLE resbed-agent)
