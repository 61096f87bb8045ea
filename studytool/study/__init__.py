"""Study workbooks: parameter declarations, the template, the loader, and cases to runs."""
