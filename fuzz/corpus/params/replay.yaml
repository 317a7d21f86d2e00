# Parameters for replaying the real logs of fixtures/logs through the core (golden cases).
# These logs come from indoor robots with no gas sensor, so the gas watchdog -- on by
# default, fail safe -- would retract every replay five seconds after the start. It is off
# here so the replays exercise exploring, scanning and the laser watchdog instead.
supervisor:
  gas_watchdog_enabled: false
