// A WebSocket client that offers only a subprotocol `swarm view` does not speak is refused with
// HTTP 400 and a body that names the subprotocols it does speak.
//   node check_refused.mjs WS_URL SUBPROTOCOL
// Exit 0 when refused so; prints what happened and exits 1 otherwise.
import WebSocket from "ws";

const [url, subprotocol] = process.argv.slice(2);
if (!url || !subprotocol) {
  console.error("usage: node check_refused.mjs WS_URL SUBPROTOCOL");
  process.exit(2);
}
const fail = (why) => {
  console.error(`check_refused: ${why}`);
  process.exit(1);
};
const timer = setTimeout(() => fail("no answer after 20 s"), 20000);
const ws = new WebSocket(url, [subprotocol]);
ws.on("open", () => fail(`the server accepted the subprotocol ${subprotocol} (it chose '${ws.protocol}')`));
ws.on("unexpected-response", (_req, res) => {
  let body = "";
  res.on("data", (d) => (body += d));
  res.on("end", () => {
    clearTimeout(timer);
    if (res.statusCode !== 400) fail(`HTTP ${res.statusCode}, not 400: ${body}`);
    if (!body.includes("foxglove.websocket.v1") || !body.includes("foxglove.sdk.v1"))
      fail(`the refusal does not name the subprotocols spoken: ${body}`);
    console.log(`refused ${subprotocol}: HTTP 400, ${body.trim()}`);
    process.exit(0);
  });
});
ws.on("error", (e) => fail(`error: ${e.message}`));
