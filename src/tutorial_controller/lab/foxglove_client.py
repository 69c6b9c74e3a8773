"""A Foxglove WebSocket client spoken from Python (tornado's WebSocket client), for the bridge's tests and
for a look from a terminal: the channels a server advertises, a channel's messages (subscribe), a
channel of the client's own to publish on (advertise, then data), the parameters (get, set), the status
messages a server sends back. The protocol: JSON text messages with an ``op``; binary ones with an opcode
byte (server: 1 message data, 2 time; client: 1 message data), little-endian integers::

    python -m tutorial_controller.lab.foxglove_client ws://localhost:8765    # the channel list
"""
import asyncio
import json
import struct
import sys
import time

import tornado.httpclient
import tornado.websocket

SUBPROTOCOLS = ['foxglove.sdk.v1', 'foxglove.websocket.v1']
MESSAGE_DATA = 1
MESSAGE_HEADER = struct.Struct('<BIQ')     # opcode, subscription id, timestamp (ns)
CLIENT_DATA = struct.Struct('<BI')         # opcode, client channel id


class FoxgloveClient(object):
    def __init__(self, url, timeout=30.0):
        self.loop = asyncio.new_event_loop()
        self.timeout = timeout
        self.channels = {}    # id -> advertised channel (dict)
        self.statuses = []    # status messages' texts
        self.parameters = {}  # name -> value, as the server last said
        self.data = []        # (subscription id, timestamp ns, payload bytes)
        self.server_info = None
        request = tornado.httpclient.HTTPRequest(url, connect_timeout=timeout)
        self.ws = self._run(lambda: tornado.websocket.websocket_connect(request, subprotocols=SUBPROTOCOLS))
        self._subscriptions = 0
        self._advertised = 0

    def _run(self, start, timeout=None):
        """What ``start()`` (a call making a future of tornado's) comes to, on this client's own loop."""
        async def awaited():
            return await start()
        return self.loop.run_until_complete(asyncio.wait_for(awaited(), timeout or self.timeout))

    def _take(self, message):
        if isinstance(message, bytes):
            if message[0] == MESSAGE_DATA:
                _, subscription, stamp = MESSAGE_HEADER.unpack_from(message)
                self.data.append((subscription, stamp, message[MESSAGE_HEADER.size:]))
            return
        message = json.loads(message)
        op = message.get('op')
        if op == 'serverInfo':
            self.server_info = message
        elif op == 'advertise':
            self.channels.update({channel['id']: channel for channel in message['channels']})
        elif op == 'unadvertise':
            for channel_id in message['channelIds']:
                self.channels.pop(channel_id, None)
        elif op == 'status':
            self.statuses.append(message['message'])
        elif op == 'parameterValues':
            self.parameters.update({p['name']: p.get('value') for p in message['parameters']})

    def wait_for(self, condition, timeout=None, what='a condition'):
        """Reads the server's messages until ``condition()`` holds; TimeoutError with ``what`` otherwise."""
        deadline = time.monotonic() + (timeout or self.timeout)
        while not condition():
            left = deadline - time.monotonic()
            if left <= 0:
                raise TimeoutError('no %s within %g s' % (what, timeout or self.timeout))
            try:
                message = self._run(self.ws.read_message, left)
            except asyncio.TimeoutError:
                continue
            if message is None:
                raise ConnectionError('the server closed the connection')
            self._take(message)

    def send(self, op, **fields):
        self._run(lambda: self.ws.write_message(json.dumps(dict(fields, op=op))))

    def topic_channel(self, topic):
        return next((c for c in self.channels.values() if c['topic'] == topic), None)

    def subscribe(self, topic):
        """A subscription id for the channel of ``topic`` (waited for)."""
        self.wait_for(lambda: self.topic_channel(topic) is not None, what='channel %s' % topic)
        self._subscriptions += 1
        self.send('subscribe', subscriptions=[{'id': self._subscriptions, 'channelId': self.topic_channel(topic)['id']}])
        return self._subscriptions

    def messages(self, subscription):
        return [(stamp, payload) for s, stamp, payload in self.data if s == subscription]

    def advertise(self, topic, schema_name, encoding='json'):
        self._advertised += 1
        self.send('advertise', channels=[{'id': self._advertised, 'topic': topic, 'encoding': encoding,
                                          'schemaName': schema_name}])
        return self._advertised

    def publish(self, channel_id, payload):
        if isinstance(payload, (dict, list)):
            payload = json.dumps(payload).encode('utf-8')
        self._run(lambda: self.ws.write_message(CLIENT_DATA.pack(1, channel_id) + payload, binary=True))

    def get_parameters(self, names, request_id='get'):
        self.send('getParameters', parameterNames=list(names), id=request_id)

    def set_parameters(self, values, request_id='set'):
        self.send('setParameters', parameters=[{'name': n, 'value': v} for n, v in values.items()], id=request_id)

    def close(self):
        self.ws.close()
        self.loop.close()


def main(argv=None):
    argv = sys.argv[1:] if argv is None else argv
    client = FoxgloveClient(argv[0] if argv else 'ws://localhost:8765')
    client.wait_for(lambda: client.channels, what='channel')
    time.sleep(1.0)
    client.wait_for(lambda: True)
    for channel in sorted(client.channels.values(), key=lambda c: c['topic']):
        print('%-40s %-60s %s/%s' % (channel['topic'], channel['schemaName'], channel.get('schemaEncoding'),
                                     channel['encoding']))
    client.close()


if __name__ == '__main__':
    main()
