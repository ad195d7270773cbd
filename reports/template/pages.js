// Shared by batch.html and family.html: element creation that only ever sets text.
function archimedesElement(tag, text, cls) {
  var e = document.createElement(tag);
  if (text !== undefined && text !== null) e.textContent = String(text);
  if (cls) e.className = cls;
  return e;
}

// A table cell linking an assembly's own report (empty when it has none).
function archimedesReportCell(href) {
  var cell = archimedesElement('td');
  if (href) {
    var a = archimedesElement('a', 'report');
    a.href = href;
    cell.appendChild(a);
  }
  return cell;
}
