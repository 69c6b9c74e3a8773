#!/usr/bin/env python3
"""A user-space Ethernet relay between two interfaces, with delay, loss and cuts (no netem needed).

  multimachine_relay.py relay IF_A IF_B CONTROL_SOCKET   bridge IF_A <-> IF_B until SIGTERM
  multimachine_relay.py offload-off IF                   no checksum/segmentation offload on IF

Run ``relay`` in a network namespace that holds one end of each of two veth pairs; every frame one side
sends (ARP included) is passed to the other, after ``delay`` seconds, unless it is lost (probability
``loss``) or the link is cut. Commands arrive as datagrams on the UNIX socket CONTROL_SOCKET (a file path,
so it works across namespaces): ``delay 0.02``, ``loss 0.01``, ``cut``, ``restore``, ``stats`` (the answer
goes back to the sender). Each direction is delayed and lossy on its own, as a real link would be.

The sending ends need ``offload-off``: with checksum or segmentation offload a veth hands over frames with
partial checksums or of 64 kB, which a packet socket cannot send on. Standard library only."""
import ctypes
import fcntl
import heapq
import os
import random
import select
import signal
import socket
import struct
import sys
import time

ETH_P_ALL = 0x0003
PACKET_OUTGOING = 4
SIOCETHTOOL = 0x8946
# legacy ethtool "set" commands (struct ethtool_value {u32 cmd; u32 data})
ETHTOOL_STXCSUM, ETHTOOL_SSG, ETHTOOL_STSO, ETHTOOL_SGSO, ETHTOOL_SGRO = 0x17, 0x19, 0x1f, 0x24, 0x2c


def offload_off(ifname):
    sock = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    try:
        for cmd in (ETHTOOL_STSO, ETHTOOL_SGSO, ETHTOOL_SGRO, ETHTOOL_SSG, ETHTOOL_STXCSUM):
            value = ctypes.create_string_buffer(struct.pack('II', cmd, 0))
            request = struct.pack('16sP16x', ifname.encode(), ctypes.addressof(value))
            try:
                fcntl.ioctl(sock, SIOCETHTOOL, request)
            except OSError as error:
                sys.stderr.write('offload-off %s: ethtool command 0x%x: %s\n' % (ifname, cmd, error))
    finally:
        sock.close()


class Relay(object):
    def __init__(self, if_a, if_b, control_path, seed=1):
        self.ports = []
        for name in (if_a, if_b):
            sock = socket.socket(socket.AF_PACKET, socket.SOCK_RAW, socket.htons(ETH_P_ALL))
            sock.bind((name, 0))
            sock.setblocking(False)
            self.ports.append(sock)
        if os.path.exists(control_path):
            os.unlink(control_path)
        self.control = socket.socket(socket.AF_UNIX, socket.SOCK_DGRAM)
        self.control.bind(control_path)
        self.delay, self.loss, self.cut = 0.0, 0.0, False
        self.rng = random.Random(seed)
        self.queue = []            # (due, seq, out port index, frame)
        self.seq = 0
        self.counts = {'passed': 0, 'lost': 0, 'cut': 0}
        self.running = True

    def handle_control(self):
        data, sender = self.control.recvfrom(1024)
        words = data.decode().split()
        answer = 'ok'
        if words[:1] == ['delay']:
            self.delay = float(words[1])
        elif words[:1] == ['loss']:
            self.loss = float(words[1])
        elif words[:1] == ['cut']:
            self.cut = True
        elif words[:1] == ['restore']:
            self.cut = False
        elif words[:1] == ['stats']:
            answer = 'delay %g loss %g cut %s passed %d lost %d cut %d' % (
                self.delay, self.loss, self.cut, self.counts['passed'], self.counts['lost'], self.counts['cut'])
        else:
            answer = 'unknown command %r' % data
        if sender:
            try:
                self.control.sendto(answer.encode(), sender)
            except OSError:
                pass

    def take(self, index):
        sock = self.ports[index]
        while True:
            try:
                frame, address = sock.recvfrom(65536)
            except BlockingIOError:
                return
            except OSError as error:          # ENETDOWN while an end is (re)configured: a lost frame
                self.counts['lost'] += 1
                sys.stderr.write('relay: %s\n' % error)
                return
            if address[2] == PACKET_OUTGOING:     # our own sends, seen again
                continue
            if self.cut:
                self.counts['cut'] += 1
                continue
            if self.loss > 0 and self.rng.random() < self.loss:
                self.counts['lost'] += 1
                continue
            self.seq += 1
            heapq.heappush(self.queue, (time.monotonic() + self.delay, self.seq, 1 - index, frame))

    def send_due(self):
        now = time.monotonic()
        while self.queue and self.queue[0][0] <= now:
            _, _, out, frame = heapq.heappop(self.queue)
            if self.cut:                        # frames in flight when the cable is pulled are lost too
                self.counts['cut'] += 1
                continue
            try:
                self.ports[out].send(frame)
                self.counts['passed'] += 1
            except OSError:
                self.counts['lost'] += 1

    def run(self):
        readable = self.ports + [self.control]
        while self.running:
            timeout = max(0.0, self.queue[0][0] - time.monotonic()) if self.queue else 0.5
            try:
                ready, _, _ = select.select(readable, [], [], timeout)
            except InterruptedError:
                continue
            for sock in ready:
                if sock is self.control:
                    self.handle_control()
                else:
                    self.take(self.ports.index(sock))
            self.send_due()


def main(argv):
    if len(argv) == 3 and argv[1] == 'offload-off':
        offload_off(argv[2])
        return 0
    if len(argv) == 5 and argv[1] == 'relay':
        relay = Relay(argv[2], argv[3], argv[4])

        def stop(signum, frame):
            relay.running = False
        signal.signal(signal.SIGTERM, stop)
        signal.signal(signal.SIGINT, stop)
        relay.run()
        return 0
    sys.stderr.write(__doc__)
    return 2


if __name__ == '__main__':
    sys.exit(main(sys.argv))
