"""Pure numpy geometry shared by every stage; imports nothing else of linework."""
