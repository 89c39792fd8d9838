# SPDX-License-Identifier: Apache-2.0
"""compute_many on the ComputeStrategyBatch stream, against the real server: 10,000
scenarios in order, an error item that does not end the stream, laziness on an endless
iterable, local input errors, the async variant. Skipped only when the server answers
UNIMPLEMENTED (a server without the method)."""

import asyncio
import dataclasses
import itertools
import random
import time

import pytest

import evasion_client as ec


def scenario(i):
    """Scenario i: 1 + i % 5 evaders (so a shifted answer has the wrong length), seeded."""
    rnd = random.Random(i)
    n = 1 + i % 5
    return ec.Scenario([(rnd.uniform(-10, 10), rnd.uniform(-10, 10)) for _ in range(n)],
                       0.2, 0.6, algorithm="SEQ_GREC" if i % 2 else "EXACT",
                       include_intercepts=False)


@pytest.fixture(scope="module")
def client(target):
    with ec.Client(target) as c:
        try:
            list(c.compute_many([scenario(0)]))
        except ec.Unimplemented:
            pytest.skip("the server has no ComputeStrategyBatch (UNIMPLEMENTED)")
        yield c


def strip(r):
    return dataclasses.replace(r, compute_seconds=0.0)


def test_ten_thousand_scenarios_come_back_in_order(client):
    count = 10_000
    start = time.monotonic()
    results = list(client.compute_many((scenario(i) for i in range(count)), timeout=300))
    seconds = time.monotonic() - start
    print(f"\ncompute_many: {count} scenarios in {seconds:.2f} s "
          f"({count / seconds:.0f} scenarios/s, one stream)")
    assert len(results) == count
    assert all(isinstance(r, ec.StrategyResult) for r in results)
    assert [len(r.speeds) for r in results] == [1 + i % 5 for i in range(count)]
    # Every 97th answer equals the unary call's for the same scenario.
    for i in range(0, count, 97):
        s = scenario(i)
        want = client.compute_strategy(s.evaders, s.u_min, s.u_max, algorithm=s.algorithm,
                                       include_intercepts=False)
        assert strip(results[i]) == strip(want), i


def test_a_bad_scenario_is_an_error_item_and_the_stream_goes_on(client):
    items = [scenario(i) for i in range(40)]
    items[17] = dataclasses.replace(items[17], u_max=1.2)
    items[30] = {"evaders": [(1, 2)], "u_min": 0.5, "u_max": 0.3}
    results = list(client.compute_many(items))
    assert len(results) == 40
    assert isinstance(results[17], ec.InvalidArgument) and results[17].field == "u_max"
    assert results[17].message == "u_max must be < 1 (got 1.2)"
    assert isinstance(results[30], ec.EvasionError) and results[30].field in ("u_min", "u_max")
    good = [i for i in range(40) if i not in (17, 30)]
    assert [len(results[i].speeds) for i in good] == [1 + i % 5 for i in good]
    with pytest.raises(ec.InvalidArgument) as e:
        list(client.compute_many(items, errors="raise"))
    assert e.value.field == "u_max"


def test_the_iterable_is_consumed_lazily_and_closing_cancels(client):
    pulled = 0

    def endless():
        nonlocal pulled
        for i in itertools.count():
            pulled += 1
            yield scenario(i)

    answers = client.compute_many(endless(), timeout=60)
    first = list(itertools.islice(answers, 200))
    answers.close()  # cancels the stream
    assert len(first) == 200 and pulled >= 200
    # Bounded by flow control (HTTP/2 windows and the server's read-ahead), not the input.
    assert pulled < 20_000, pulled
    assert [len(r.speeds) for r in first] == [1 + i % 5 for i in range(200)]


def test_a_scenario_that_is_not_one_raises_after_the_answers_before_it(client):
    items = [scenario(0), scenario(1), {"evaders": [(1, 2, 3)], "u_min": 0.2, "u_max": 0.6},
             scenario(3)]
    got = []
    with pytest.raises(ec.InvalidArgument) as e:
        for r in client.compute_many(items):
            got.append(r)
    assert len(got) == 2 and e.value.field == "evaders[0]"
    assert e.value.message.startswith("scenario 2: ")


def test_an_empty_iterable_is_an_empty_answer(client):
    assert list(client.compute_many([])) == []


def test_async_compute_many_in_order_from_an_async_iterable(client, target):
    async def source(count):
        for i in range(count):
            yield scenario(i)

    async def main():
        async with ec.AsyncClient(target) as c:
            a = [r async for r in c.compute_many(source(500))]
            b = [r async for r in c.compute_many([scenario(i) for i in range(500)])]
            return a, b

    a, b = asyncio.run(main())
    want = list(client.compute_many(scenario(i) for i in range(500)))
    assert [strip(r) for r in a] == [strip(r) for r in b] == [strip(r) for r in want]


def test_past_the_servers_item_cap_the_answers_held_come_then_resource_exhausted(client):
    import harness  # tests/e2e/harness.py (conftest puts it on the path)
    with harness.Server("--batch-max-items", "5") as small:
        with ec.Client(small.grpc_target()) as c:
            got = []
            with pytest.raises(ec.ResourceExhausted) as e:
                for r in c.compute_many(scenario(i) for i in range(8)):
                    got.append(r)
    assert [len(r.speeds) for r in got] == [1 + i % 5 for i in range(5)]
    assert "--batch-max-items" in e.value.message
