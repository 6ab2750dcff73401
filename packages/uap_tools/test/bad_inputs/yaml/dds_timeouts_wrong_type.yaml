# startup_s must be a number of seconds.
timeouts:
  startup_s: soon
