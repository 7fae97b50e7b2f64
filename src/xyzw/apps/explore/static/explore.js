// The explorer's glue: after each update the server says which input fields take new values, which
// elements show, and which fields hold bad input. It only copies what the server computed: no maths here.
document.body.addEventListener("xyzw-update", function (event) {
  var d = event.detail || {};
  Object.entries(d.values || {}).forEach(function ([id, value]) {
    var el = document.getElementById(id);
    if (el) { el.value = value; }
  });
  Object.entries(d.shown || {}).forEach(function ([id, on]) {
    var el = document.getElementById(id);
    if (el) { el.hidden = !on; }
  });
  Object.entries(d.invalid || {}).forEach(function ([id, bad]) {
    var el = document.getElementById(id);
    if (el) { if (bad) { el.setAttribute("aria-invalid", "true"); } else { el.removeAttribute("aria-invalid"); } }
  });
  document.body.dataset.updates = String(Number(document.body.dataset.updates || 0) + 1);
});
// an update the server could not make (a fault of the explorer, not of the input): say so on the page
document.body.addEventListener("xyzw-error", function (event) {
  var el = document.getElementById("explorer-status");
  if (el) { el.textContent = "update failed: " + ((event.detail || {}).message || "unknown error"); }
});
