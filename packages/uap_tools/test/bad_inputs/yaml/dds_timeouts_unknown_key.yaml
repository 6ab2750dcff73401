# A misspelt key: startup instead of startup_s.
timeouts:
  startup: 5
