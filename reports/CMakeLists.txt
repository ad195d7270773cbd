# The HTML report (templates, assets, and the code that fills them) arrives with its issue;
# nothing is built here yet.
