# colc's service layer (docs/runtime.md): work that goes on while the behaviour
# runs -- the MQTT link, for one -- registers a step in _services, and every wait
# point of the program (a drive's wait, Delay, Idle, between loop() passes) runs
# those steps, each within SERVICE_BUDGET_S, at least every SERVICE_SLICE_S.
# A program without a service sleeps its waits whole, as it always did.
_services = []
SERVICE_SLICE_S = 0.005
SERVICE_BUDGET_S = 0.003


def service(budget=SERVICE_BUDGET_S):
    """One bounded step of every service: each stops its work once budget
    seconds have passed (after at least one packet)."""
    for step in _services:
        step(budget)


def wait_until(deadline):
    """Wait until monotonic() reaches deadline (at once when it has), serving
    the services meanwhile; a step never runs past the deadline's budget, so a
    wait still ends on time (docs/language.md#time)."""
    left = deadline - monotonic()
    if not _services:
        if left > 0:
            sleep(left)
        return
    while True:
        service(min(SERVICE_BUDGET_S, max(left, 0.0)))
        left = deadline - monotonic()
        if left <= 0:
            return
        sleep(min(left, SERVICE_SLICE_S))
        left = deadline - monotonic()
        if left <= 0:
            return
