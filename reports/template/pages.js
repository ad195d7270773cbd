// Shared by batch.html and family.html: element creation that only ever sets text.
function archimedesElement(tag, text, cls) {
  var e = document.createElement(tag);
  if (text !== undefined && text !== null) e.textContent = String(text);
  if (cls) e.className = cls;
  return e;
}
