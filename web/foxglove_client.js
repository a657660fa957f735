// A small client of the Foxglove WebSocket protocol v1 (subprotocol foxglove.websocket.v1):
// JSON text ops from the server (serverInfo, advertise, unadvertise, status), binary frames
// (opcode 1 message data: u32 subscription id, u64 log time ns, payload; opcode 2 time: u64 ns;
// little endian), and our replay control op (docs/live-view.md). It subscribes to every JSON
// channel whose topic the page asks for and hands over parsed messages with their time in s.

export const SUBPROTOCOL = 'foxglove.websocket.v1';

export class FoxgloveClient {
  /// handlers: onOpen(), onServerInfo(info), onAdvertise(channels), onMessage(topic, t_s, msg),
  /// onTime(t_s), onStatus(status), onClose(event). topics: the topics to subscribe to; those in
  /// rawTopics reach onMessage as their JSON text, for the page to parse only what it needs.
  constructor(url, topics, handlers, rawTopics = []) {
    this.handlers = handlers;
    this.topics = new Set(topics);
    this.rawTopics = new Set(rawTopics);
    this.channels = new Map();       // channel id -> channel
    this.subscriptions = new Map();  // subscription id -> channel
    this.nextSubscription = 1;
    this.decoder = new TextDecoder();
    this.ws = new WebSocket(url, [SUBPROTOCOL]);
    this.ws.binaryType = 'arraybuffer';
    this.ws.onopen = () => this.handlers.onOpen?.();
    this.ws.onclose = (e) => this.handlers.onClose?.(e);
    this.ws.onmessage = (e) => {
      if (typeof e.data === 'string') this.#text(JSON.parse(e.data));
      else this.#binary(e.data);
    };
  }

  #text(msg) {
    switch (msg.op) {
      case 'serverInfo':
        this.handlers.onServerInfo?.(msg);
        break;
      case 'advertise': {
        const subs = [];
        for (const ch of msg.channels) {
          this.channels.set(ch.id, ch);
          if (this.topics.has(ch.topic) && ch.encoding === 'json') {
            const id = this.nextSubscription++;
            this.subscriptions.set(id, ch);
            subs.push({ id, channelId: ch.id });
          }
        }
        if (subs.length) this.send({ op: 'subscribe', subscriptions: subs });
        this.handlers.onAdvertise?.(msg.channels);
        break;
      }
      case 'unadvertise':
        for (const id of msg.channelIds) this.channels.delete(id);
        for (const [sid, ch] of this.subscriptions)
          if (msg.channelIds.includes(ch.id)) this.subscriptions.delete(sid);
        break;
      case 'status':
        this.handlers.onStatus?.(msg);
        break;
      default:
        break;  // ops the page does not use (parameters, services, ...)
    }
  }

  #binary(buffer) {
    const view = new DataView(buffer);
    const opcode = view.getUint8(0);
    if (opcode === 1) {
      const ch = this.subscriptions.get(view.getUint32(1, true));
      if (!ch) return;  // unsubscribed meanwhile
      const t = Number(view.getBigUint64(5, true)) * 1e-9;
      const text = this.decoder.decode(new Uint8Array(buffer, 13));
      this.handlers.onMessage?.(ch.topic, t, this.rawTopics.has(ch.topic) ? text : JSON.parse(text));
    } else if (opcode === 2) {
      this.handlers.onTime?.(Number(view.getBigUint64(1, true)) * 1e-9);
    }
  }

  send(obj) {
    if (this.ws.readyState === WebSocket.OPEN) this.ws.send(JSON.stringify(obj));
  }

  /// Replay control: action "pause" | "resume" | "step" | "seek" (time in s for seek).
  replay(action, time) {
    const msg = { op: 'tandem.replay', action };
    if (action === 'seek') msg.time = time;
    this.send(msg);
  }

  close() {
    this.ws.close();
  }
}
