#!/usr/bin/env python3
"""Writes a swarm scenario of N e-pucks at 4 robots per m^2 (the density of
bench/bench_sim), each evolving obstacle avoidance online with its own
RobotController, e.g. scenarios/swarm_200.xml:

    python3 scripts/make_swarm_scenario.py 200 > scenarios/swarm_200.xml
"""
import math
import sys


def main():
    if len(sys.argv) != 2 or not sys.argv[1].isdigit() or not 2 <= int(sys.argv[1]) <= 1000:
        sys.exit("usage: make_swarm_scenario.py N   (2 <= N <= 1000 robots)")
    n = int(sys.argv[1])
    side = math.ceil(math.sqrt(n))
    size = 0.5 * math.sqrt(n)  # m: 4 robots per m^2
    spacing = size / side
    out = [
        '<?xml version="1.0"?>',
        f'<!-- {n} e-pucks, 4 per m^2, each evolving obstacle avoidance online',
        '     (Floreano & Mondada 1994 fitness) with its own NEAT population; the',
        '     other robots are its obstacles. Written by',
        f'       python3 scripts/make_swarm_scenario.py {n}',
        '     Runs headless (about real time on one core):',
        f'       swarmsim scenarios/swarm_{n}.xml --seconds 60 --output runs/swarm{n} -->',
        '<Scenario>',
        '  <World timeStep="0.01" duration="600" seed="1"/>',
        f'  <Map width="{size:.3f}" length="{size:.3f}" wallHeight="0.08" wallColor="brown"/>',
    ]
    for i in range(n):
        x = (i % side - (side - 1) / 2) * spacing
        y = (i // side - (side - 1) / 2) * spacing
        yaw = (i * 137) % 360  # varied headings
        out.append(f'  <Robot type="epuck" name="r{i}" x="{x:.3f}" y="{y:.3f}" yaw="{yaw}">'
                   '<Sensor type="infrared" name="ir"/></Robot>')
    out.append('  <Plugin name="libann.so"/>')
    for i in range(n):
        out.append(
            f'  <Controller name="c{i}" type="Plugin:libann.so" class="RobotController" robotToControl="r{i}">'
            '<Param name="algorithm" value="neat"/><Param name="PopulationSize" value="10"/>'
            '<Param name="fitness" value="obstacle-avoidance"/><Param name="ticksPerDriver" value="1000"/>'
            '<Param name="inputs" value="ir,bias"/></Controller>')
    out.append('</Scenario>')
    print('\n'.join(out))


if __name__ == '__main__':
    main()
